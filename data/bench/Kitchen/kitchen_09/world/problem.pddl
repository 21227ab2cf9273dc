(define (problem kitchen-09)
  (:domain skills)
  (:objects
    red_bowl - bowl
    water_cup - cup
    rack - rack
    table - table
    knife plate - tool
    spoon - utensil)
  (:init
    (full water_cup)
    (hand_free)
    (on_rack knife rack)
    (on_rack plate rack)
    (on_rack red_bowl rack)
    (on_rack water_cup rack)
    (on_table spoon table))
  (:goal (and
    (filled red_bowl)
    (on_table plate table)
    (stirred red_bowl))))
