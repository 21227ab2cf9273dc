; learned from demo_22_push_box
(define (domain push-box)
  (:requirements :strips :typing)
  (:types
    item spot - object)
  (:predicates
    (at ?x - item ?y - spot)
    (hand_free))
  (:action push
    :parameters (?o - item ?from - spot ?to - spot)
    :precondition (and (hand_free) (at ?o ?from))
    :effect (and (at ?o ?to) (not (at ?o ?from)))))
