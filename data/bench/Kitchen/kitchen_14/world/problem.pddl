(define (problem kitchen-14)
  (:domain skills)
  (:objects
    orange_bowl - bowl
    tissue - cloth
    milk_cup mug - cup
    rack - rack
    table - table
    plate - tool
    spatula - utensil)
  (:init
    (flat tissue)
    (full milk_cup)
    (hand_free)
    (on_rack milk_cup rack)
    (on_rack mug rack)
    (on_rack orange_bowl rack)
    (on_rack plate rack)
    (on_table spatula table)
    (on_table tissue table))
  (:goal (and
    (filled orange_bowl)
    (folded tissue)
    (on_table plate table)
    (stirred orange_bowl))))
