; learned from demo_29_stack_clear
(define (domain stack-clear)
  (:requirements :strips :typing)
  (:types
    block - item
    item - object)
  (:predicates
    (below ?x - block ?y - block)
    (hand_empty)
    (holding ?x - item)
    (is_clear ?x - block)
    (on_table ?x - item))
  (:action pick_up_block
    :parameters (?top - block)
    :precondition (and (hand_empty) (on_table ?top) (is_clear ?top))
    :effect (and (holding ?top) (not (hand_empty)) (not (on_table ?top)) (not (is_clear ?top))))
  (:action stack_block
    :parameters (?top - block ?bottom - block)
    :precondition (and (holding ?top) (is_clear ?bottom))
    :effect (and (below ?bottom ?top) (is_clear ?top) (hand_empty) (not (holding ?top)) (not (is_clear ?bottom)))))
