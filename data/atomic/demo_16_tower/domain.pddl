; learned from demo_16_tower
(define (domain tower)
  (:requirements :strips :typing)
  (:types
    block - item
    item - object)
  (:predicates
    (arm-empty)
    (grasping ?x - item)
    (nothing-on ?x - block)
    (on-table ?x - item)
    (stacked-on ?x - block ?y - block))
  (:action pick-block
    :parameters (?b1 - block)
    :precondition (and (arm-empty) (on-table ?b1) (nothing-on ?b1))
    :effect (and (grasping ?b1) (not (arm-empty)) (not (on-table ?b1)) (not (nothing-on ?b1))))
  (:action stack-on
    :parameters (?b1 - block ?b2 - block)
    :precondition (and (grasping ?b1) (nothing-on ?b2))
    :effect (and (stacked-on ?b1 ?b2) (nothing-on ?b1) (arm-empty) (not (grasping ?b1)) (not (nothing-on ?b2))))
  (:action unstack-from
    :parameters (?b1 - block ?b2 - block)
    :precondition (and (arm-empty) (stacked-on ?b1 ?b2) (nothing-on ?b1))
    :effect (and (grasping ?b1) (nothing-on ?b2) (not (arm-empty)) (not (stacked-on ?b1 ?b2)) (not (nothing-on ?b1)))))
