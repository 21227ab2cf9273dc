(define (problem task-17)
  (:domain wipe-table)
  (:objects
    rag - cloth
    table - surface)
  (:init
    (hand_free)
    (on_table rag)
    (dirty table))
  (:goal (and (clean table))))
