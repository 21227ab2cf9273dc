; learned from demo_41_uncover_pot
(define (domain uncover-pot)
  (:requirements :strips :typing)
  (:types
    lid - item
    item pot - object)
  (:predicates
    (hand_free)
    (holding ?x - item)
    (in_pot ?x - item ?y - pot)
    (lid_on ?x - lid ?y - pot)
    (on_table ?x - item)
    (uncovered ?x - pot))
  (:action uncover_pot
    :parameters (?l - lid ?p - pot)
    :precondition (and (hand_free) (lid_on ?l ?p))
    :effect (and (uncovered ?p) (on_table ?l) (not (lid_on ?l ?p))))
  (:action take_out_of_pot
    :parameters (?o - item ?p - pot)
    :precondition (and (hand_free) (in_pot ?o ?p) (uncovered ?p))
    :effect (and (holding ?o) (not (hand_free)) (not (in_pot ?o ?p)))))
