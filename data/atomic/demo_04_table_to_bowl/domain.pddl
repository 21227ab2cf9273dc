; learned from demo_04_table_to_bowl
(define (domain table-to-bowl)
  (:requirements :strips :typing)
  (:types
    bowl item - object)
  (:predicates
    (hand_free)
    (holding ?x - item)
    (in_bowl ?x - item ?y - bowl)
    (on_table ?x - item))
  (:action pick_up
    :parameters (?o - item)
    :precondition (and (hand_free) (on_table ?o))
    :effect (and (holding ?o) (not (hand_free)) (not (on_table ?o))))
  (:action put_in_bowl
    :parameters (?o - item ?b - bowl)
    :precondition (and (holding ?o))
    :effect (and (in_bowl ?o ?b) (hand_free) (not (holding ?o)))))
