; learned from demo_40_bowl_to_pot
(define (domain bowl-to-pot)
  (:requirements :strips :typing)
  (:types
    bowl item pot - object)
  (:predicates
    (hand_free)
    (holding ?x - item)
    (in_bowl ?x - item ?y - bowl)
    (in_pot ?x - item ?y - pot))
  (:action pick_from_bowl
    :parameters (?o - item ?b - bowl)
    :precondition (and (hand_free) (in_bowl ?o ?b))
    :effect (and (holding ?o) (not (hand_free)) (not (in_bowl ?o ?b))))
  (:action put_in_pot
    :parameters (?o - item ?p - pot)
    :precondition (and (holding ?o))
    :effect (and (in_pot ?o ?p) (hand_free) (not (holding ?o)))))
