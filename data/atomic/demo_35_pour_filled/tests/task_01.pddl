(define (problem task-35)
  (:domain pour-filled)
  (:objects
    bowl - bowl
    jug - item)
  (:init
    (hand_free)
    (on_table jug)
    (filled jug))
  (:goal (and (filled bowl))))
