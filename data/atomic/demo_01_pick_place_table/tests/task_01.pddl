(define (problem task-01)
  (:domain pick-place-table)
  (:objects
    apple - item)
  (:init
    (hand_free)
    (on_table apple))
  (:goal (and (holding apple))))
