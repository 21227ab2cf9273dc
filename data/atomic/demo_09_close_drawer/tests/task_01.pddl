(define (problem task-09)
  (:domain close-drawer)
  (:objects
    d1 - drawer)
  (:init
    (handempty)
    (drawer_open d1))
  (:goal (and (drawer_closed d1))))
