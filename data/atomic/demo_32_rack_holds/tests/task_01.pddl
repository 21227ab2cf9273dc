(define (problem task-32)
  (:domain rack-holds)
  (:objects
    cup - item
    rack - rack)
  (:init
    (hand_free)
    (on_table cup))
  (:goal (and (rack_holds rack cup))))
