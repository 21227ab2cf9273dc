; learned from demo_07_pot_to_table
(define (domain pot-to-table)
  (:requirements :strips :typing)
  (:types
    item pot - object)
  (:predicates
    (hand_free)
    (holding ?x - item)
    (in_pot ?x - item ?y - pot)
    (on_table ?x - item))
  (:action take_out_of_pot
    :parameters (?o - item ?p - pot)
    :precondition (and (hand_free) (in_pot ?o ?p))
    :effect (and (holding ?o) (not (hand_free)) (not (in_pot ?o ?p))))
  (:action put_down
    :parameters (?o - item)
    :precondition (and (holding ?o))
    :effect (and (on_table ?o) (hand_free) (not (holding ?o)))))
