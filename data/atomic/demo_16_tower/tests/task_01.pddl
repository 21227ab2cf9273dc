(define (problem task-16)
  (:domain tower)
  (:objects
    b c - block)
  (:init
    (arm-empty)
    (on-table b)
    (on-table c)
    (nothing-on b)
    (nothing-on c))
  (:goal (and (stacked-on b c))))
