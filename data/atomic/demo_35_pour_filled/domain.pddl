; learned from demo_35_pour_filled
(define (domain pour-filled)
  (:requirements :strips :typing)
  (:types
    bowl item - object)
  (:predicates
    (filled ?x - object)
    (hand_free)
    (holding ?x - item)
    (on_table ?x - item))
  (:action pick_up
    :parameters (?x - item)
    :precondition (and (hand_free) (on_table ?x))
    :effect (and (holding ?x) (not (hand_free)) (not (on_table ?x))))
  (:action pour_liquid
    :parameters (?x - item ?y - bowl)
    :precondition (and (holding ?x) (filled ?x))
    :effect (and (filled ?y) (not (filled ?x)))))
