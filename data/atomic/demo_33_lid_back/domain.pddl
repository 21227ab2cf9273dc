; learned from demo_33_lid_back
(define (domain lid-back)
  (:requirements :strips :typing)
  (:types
    lid - item
    item pot - object)
  (:predicates
    (grasping ?x - item)
    (gripper_empty)
    (lid_on ?x - lid ?y - pot))
  (:action take_off_lid
    :parameters (?cover - lid ?container - pot)
    :precondition (and (gripper_empty) (lid_on ?cover ?container))
    :effect (and (grasping ?cover) (not (gripper_empty)) (not (lid_on ?cover ?container))))
  (:action put_on_lid
    :parameters (?cover - lid ?container - pot)
    :precondition (and (grasping ?cover))
    :effect (and (lid_on ?cover ?container) (gripper_empty) (not (grasping ?cover)))))
