(define (problem task-08)
  (:domain open-drawer)
  (:objects
    top_drawer - drawer)
  (:init
    (hand_free)
    (is_closed top_drawer))
  (:goal (and (is_open top_drawer))))
