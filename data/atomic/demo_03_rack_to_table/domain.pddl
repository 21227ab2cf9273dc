; learned from demo_03_rack_to_table
(define (domain rack-to-table)
  (:requirements :strips :typing)
  (:types
    item rack - object)
  (:predicates
    (gripper_empty)
    (in_hand ?x - item)
    (on-rack ?x - item ?y - rack)
    (on-table ?x - item))
  (:action take_from_rack
    :parameters (?x - item ?y - rack)
    :precondition (and (gripper_empty) (on-rack ?x ?y))
    :effect (and (in_hand ?x) (not (gripper_empty)) (not (on-rack ?x ?y))))
  (:action put_on_table
    :parameters (?x - item)
    :precondition (and (in_hand ?x))
    :effect (and (on-table ?x) (gripper_empty) (not (in_hand ?x)))))
