(define (problem task-26)
  (:domain bowl-contains)
  (:objects
    bowl - bowl
    grape - item)
  (:init
    (hand_free)
    (on_table grape))
  (:goal (and (bowl_contains bowl grape))))
