; learned from demo_01_pick_place_table
(define (domain pick-place-table)
  (:requirements :strips :typing)
  (:types
    item - object)
  (:predicates
    (hand_free)
    (holding ?x - item)
    (on_table ?x - item))
  (:action pick_up
    :parameters (?o - item)
    :precondition (and (hand_free) (on_table ?o))
    :effect (and (holding ?o) (not (hand_free)) (not (on_table ?o))))
  (:action put_down
    :parameters (?o - item)
    :precondition (and (holding ?o))
    :effect (and (on_table ?o) (hand_free) (not (holding ?o)))))
