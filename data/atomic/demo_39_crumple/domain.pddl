; learned from demo_39_crumple
(define (domain crumple)
  (:requirements :strips :typing)
  (:types
    cloth - item
    item - object)
  (:predicates
    (crumpled ?x - cloth)
    (flat ?x - cloth)
    (hand_free))
  (:action crumple
    :parameters (?c - cloth)
    :precondition (and (hand_free) (flat ?c))
    :effect (and (crumpled ?c) (not (flat ?c)))))
