(define (problem combo-17)
  (:domain skills)
  (:objects
    blue_block brown_block red_block white_block - block
    white_bowl - bowl
    water_cup - cup
    blue_drawer - drawer
    rack - rack
    table - table
    eraser ladle - tool
    spatula - utensil)
  (:init
    (clear blue_block)
    (clear red_block)
    (clear white_block)
    (drawer_closed blue_drawer)
    (full water_cup)
    (hand_free)
    (in_drawer eraser blue_drawer)
    (in_drawer ladle blue_drawer)
    (on_block white_block brown_block)
    (on_rack white_bowl rack)
    (on_table blue_block table)
    (on_table brown_block table)
    (on_table red_block table)
    (on_table spatula table)
    (on_table water_cup table))
  (:goal (and
    (filled white_bowl)
    (on_block brown_block blue_block)
    (on_rack water_cup rack)
    (on_table blue_block table)
    (on_table eraser table)
    (on_table red_block table)
    (on_table white_block table)
    (stirred white_bowl))))
