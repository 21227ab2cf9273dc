; learned from demo_34_stir_mixed
(define (domain stir-mixed)
  (:requirements :strips :typing)
  (:types
    bowl item - object)
  (:predicates
    (handempty)
    (holding ?x - item)
    (is_mixed ?x - bowl)
    (ontable ?x - item))
  (:action pickup
    :parameters (?obj - item)
    :precondition (and (handempty) (ontable ?obj))
    :effect (and (holding ?obj) (not (handempty)) (not (ontable ?obj))))
  (:action stir_bowl
    :parameters (?tool - item ?bowl - bowl)
    :precondition (and (holding ?tool))
    :effect (and (is_mixed ?bowl))))
