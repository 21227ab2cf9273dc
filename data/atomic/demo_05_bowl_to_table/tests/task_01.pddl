(define (problem task-05)
  (:domain bowl-to-table)
  (:objects
    bowl - bowl
    banana - item)
  (:init
    (HandEmpty)
    (InBowl banana bowl))
  (:goal (and (OnTable banana))))
