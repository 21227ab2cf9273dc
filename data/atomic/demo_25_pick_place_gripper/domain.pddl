; learned from demo_25_pick_place_gripper
(define (domain pick-place-gripper)
  (:requirements :strips :typing)
  (:types
    item - object)
  (:predicates
    (gripper_empty)
    (in_hand ?x - item)
    (on-table ?x - item))
  (:action pick
    :parameters (?item - item)
    :precondition (and (gripper_empty) (on-table ?item))
    :effect (and (in_hand ?item) (not (gripper_empty)) (not (on-table ?item))))
  (:action place
    :parameters (?item - item)
    :precondition (and (in_hand ?item))
    :effect (and (on-table ?item) (gripper_empty) (not (in_hand ?item)))))
