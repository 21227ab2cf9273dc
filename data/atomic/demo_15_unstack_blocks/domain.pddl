; learned from demo_15_unstack_blocks
(define (domain unstack-blocks)
  (:requirements :strips :typing)
  (:types
    block - item
    item - object)
  (:predicates
    (hand_free)
    (holding ?x - item)
    (is_clear ?x - block)
    (on_table ?x - item)
    (on_top_of ?x - block ?y - block))
  (:action unstack
    :parameters (?top - block ?bottom - block)
    :precondition (and (hand_free) (on_top_of ?top ?bottom) (is_clear ?top))
    :effect (and (holding ?top) (is_clear ?bottom) (not (hand_free)) (not (on_top_of ?top ?bottom)) (not (is_clear ?top))))
  (:action put_down_block
    :parameters (?top - block)
    :precondition (and (holding ?top))
    :effect (and (on_table ?top) (is_clear ?top) (hand_free) (not (holding ?top)))))
