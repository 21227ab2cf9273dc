(define (problem kitchen-09)
  (:domain meta)
  (:objects
    red_bowl - bowl
    knife plate spoon water_cup - item
    rack - rack
    table - surface)
  (:init
    (clean table)
    (full water_cup)
    (hand_free)
    (on_rack knife rack)
    (on_rack plate rack)
    (on_rack red_bowl rack)
    (on_rack water_cup rack)
    (on_table spoon))
  (:goal (and
    (full red_bowl)
    (on_table plate)
    (stirred red_bowl))))
