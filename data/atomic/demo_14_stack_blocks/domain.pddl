; learned from demo_14_stack_blocks
(define (domain stack-blocks)
  (:requirements :strips :typing)
  (:types
    block item - object)
  (:predicates
    (clear ?x - block)
    (handempty)
    (holding ?x - item)
    (on ?x - block ?y - block)
    (ontable ?x - item))
  (:action pickup
    :parameters (?top - block)
    :precondition (and (handempty) (ontable ?top) (clear ?top))
    :effect (and (holding ?top) (not (handempty)) (not (ontable ?top)) (not (clear ?top))))
  (:action stack
    :parameters (?top - block ?bottom - block)
    :precondition (and (holding ?top) (clear ?bottom))
    :effect (and (on ?top ?bottom) (clear ?top) (handempty) (not (holding ?top)) (not (clear ?bottom)))))
