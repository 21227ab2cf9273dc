; learned from demo_30_fold_flat
(define (domain fold-flat)
  (:requirements :strips :typing)
  (:types
    cloth - item
    item - object)
  (:predicates
    (handempty)
    (is_folded ?x - cloth)
    (unfolded ?x - cloth))
  (:action fold_cloth
    :parameters (?x - cloth)
    :precondition (and (handempty) (unfolded ?x))
    :effect (and (is_folded ?x) (not (unfolded ?x)))))
