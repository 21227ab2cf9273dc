; learned from demo_26_bowl_contains
(define (domain bowl-contains)
  (:requirements :strips :typing)
  (:types
    bowl item - object)
  (:predicates
    (bowl_contains ?x - bowl ?y - item)
    (hand_free)
    (holding ?x - item)
    (on_table ?x - item))
  (:action pick_up
    :parameters (?item - item)
    :precondition (and (hand_free) (on_table ?item))
    :effect (and (holding ?item) (not (hand_free)) (not (on_table ?item))))
  (:action put_into_bowl
    :parameters (?item - item ?container - bowl)
    :precondition (and (holding ?item))
    :effect (and (bowl_contains ?container ?item) (hand_free) (not (holding ?item)))))
