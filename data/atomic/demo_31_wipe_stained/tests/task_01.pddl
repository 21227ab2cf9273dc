(define (problem task-31)
  (:domain wipe-stained)
  (:objects
    sponge - cloth
    table - surface)
  (:init
    (hand_free)
    (on_table sponge)
    (stained table))
  (:goal (and (wiped table))))
