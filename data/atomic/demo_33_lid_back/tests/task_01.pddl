(define (problem task-33)
  (:domain lid-back)
  (:objects
    lid - lid
    pan - pot)
  (:init
    (gripper_empty)
    (lid_on lid pan))
  (:goal (and (grasping lid))))
