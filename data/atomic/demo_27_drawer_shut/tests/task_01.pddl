(define (problem task-27)
  (:domain drawer-shut)
  (:objects
    dr - drawer)
  (:init
    (hand_free)
    (opened dr))
  (:goal (and (shut dr))))
