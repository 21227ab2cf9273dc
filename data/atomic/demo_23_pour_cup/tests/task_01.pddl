(define (problem task-23)
  (:domain pour-cup)
  (:objects
    bowl - bowl
    cup - item)
  (:init
    (hand_free)
    (on_table cup)
    (full cup))
  (:goal (and (full bowl))))
