; learned from demo_13_cover_pot
(define (domain cover-pot)
  (:requirements :strips :typing)
  (:types
    lid - item
    item pot - object)
  (:predicates
    (covers ?x - lid ?y - pot)
    (hand_free)
    (holding ?x - item)
    (on_table ?x - item))
  (:action pick_up
    :parameters (?o - item)
    :precondition (and (hand_free) (on_table ?o))
    :effect (and (holding ?o) (not (hand_free)) (not (on_table ?o))))
  (:action put_lid_on
    :parameters (?l - lid ?p - pot)
    :precondition (and (holding ?l))
    :effect (and (covers ?l ?p) (hand_free) (not (holding ?l)))))
