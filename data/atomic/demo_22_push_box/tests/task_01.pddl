(define (problem task-22)
  (:domain push-box)
  (:objects
    box - item
    left right - spot)
  (:init
    (hand_free)
    (at box left))
  (:goal (and (at box right))))
