; learned from demo_36_push_located
(define (domain push-located)
  (:requirements :strips :typing)
  (:types
    item spot - object)
  (:predicates
    (handempty)
    (located_at ?x - item ?y - spot))
  (:action push_object
    :parameters (?obj - item ?src - spot ?dst - spot)
    :precondition (and (handempty) (located_at ?obj ?src))
    :effect (and (located_at ?obj ?dst) (not (located_at ?obj ?src)))))
