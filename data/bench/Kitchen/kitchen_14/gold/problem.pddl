(define (problem kitchen-14)
  (:domain meta)
  (:objects
    orange_bowl - bowl
    tissue - cloth
    milk_cup mug plate spatula - item
    rack - rack
    table - surface)
  (:init
    (clean table)
    (flat tissue)
    (full milk_cup)
    (hand_free)
    (on_rack milk_cup rack)
    (on_rack mug rack)
    (on_rack orange_bowl rack)
    (on_rack plate rack)
    (on_table spatula)
    (on_table tissue))
  (:goal (and
    (folded tissue)
    (full orange_bowl)
    (on_table plate)
    (stirred orange_bowl))))
