(define (problem task-24)
  (:domain rack-pour)
  (:objects
    bowl - bowl
    cup - item
    rack - rack)
  (:init
    (handempty)
    (on_rack cup rack)
    (is_full cup))
  (:goal (and (is_full bowl))))
