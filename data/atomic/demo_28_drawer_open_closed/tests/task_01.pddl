(define (problem task-28)
  (:domain drawer-open-closed)
  (:objects
    left - drawer)
  (:init
    (HandFree)
    (IsClosed left))
  (:goal (and (IsOpen left))))
