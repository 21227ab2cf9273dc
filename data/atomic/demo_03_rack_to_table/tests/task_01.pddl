(define (problem task-03)
  (:domain rack-to-table)
  (:objects
    plate - item
    rack - rack)
  (:init
    (gripper_empty)
    (on-rack plate rack))
  (:goal (and (on-table plate))))
