(define (problem task-10)
  (:domain store-in-drawer)
  (:objects
    drawer - drawer
    spoon - item)
  (:init
    (gripper_empty)
    (closed drawer)
    (ontable spoon))
  (:goal (and (inside spoon drawer) (closed drawer))))
