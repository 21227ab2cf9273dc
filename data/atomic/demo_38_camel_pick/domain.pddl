; learned from demo_38_camel_pick
(define (domain camel-pick)
  (:requirements :strips :typing)
  (:types
    item - object)
  (:predicates
    (HandFree)
    (Holding ?x - item)
    (OnTable ?x - item))
  (:action PickUp
    :parameters (?obj - item)
    :precondition (and (HandFree) (OnTable ?obj))
    :effect (and (Holding ?obj) (not (HandFree)) (not (OnTable ?obj)))))
