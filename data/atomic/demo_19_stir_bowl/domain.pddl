; learned from demo_19_stir_bowl
(define (domain stir-bowl)
  (:requirements :strips :typing)
  (:types
    bowl item - object)
  (:predicates
    (hand_free)
    (holding ?x - item)
    (on_table ?x - item)
    (stirred ?x - bowl))
  (:action pick_up
    :parameters (?o - item)
    :precondition (and (hand_free) (on_table ?o))
    :effect (and (holding ?o) (not (hand_free)) (not (on_table ?o))))
  (:action stir
    :parameters (?u - item ?b - bowl)
    :precondition (and (holding ?u))
    :effect (and (stirred ?b))))
