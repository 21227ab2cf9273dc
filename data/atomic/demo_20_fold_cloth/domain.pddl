; learned from demo_20_fold_cloth
(define (domain fold-cloth)
  (:requirements :strips :typing)
  (:types
    cloth - object)
  (:predicates
    (flat ?x - cloth)
    (folded ?x - cloth)
    (hand_free))
  (:action fold
    :parameters (?c - cloth)
    :precondition (and (hand_free) (flat ?c))
    :effect (and (folded ?c) (not (flat ?c)))))
