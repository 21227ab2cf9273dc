(define (problem kitchen-17)
  (:domain meta)
  (:objects
    orange_bowl - bowl
    napkin - cloth
    fork plate whisk - item
    rack - rack
    table - surface)
  (:init
    (clean table)
    (flat napkin)
    (hand_free)
    (on_rack fork rack)
    (on_rack orange_bowl rack)
    (on_rack plate rack)
    (on_table napkin)
    (on_table whisk))
  (:goal (and
    (on_table plate)
    (scrunched napkin)
    (stirred orange_bowl))))
