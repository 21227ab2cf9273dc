(define (problem task-42)
  (:domain bowl-off-rack)
  (:objects
    corn1 - item
    bowl1 - bowl
    rack1 - rack)
  (:init
    (hand_free)
    (on_rack bowl1 rack1)
    (on_table corn1))
  (:goal (and (in_bowl corn1 bowl1))))
