(define (problem task-25)
  (:domain pick-place-gripper)
  (:objects
    pear - item)
  (:init
    (gripper_empty)
    (on-table pear))
  (:goal (and (in_hand pear))))
