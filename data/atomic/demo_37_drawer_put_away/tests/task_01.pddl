(define (problem task-37)
  (:domain drawer-put-away)
  (:objects
    drawer - drawer
    fork - item)
  (:init
    (hand_free)
    (is_closed drawer)
    (on_table fork))
  (:goal (and (in_drawer fork drawer))))
