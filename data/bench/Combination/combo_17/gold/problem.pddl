(define (problem combo-17)
  (:domain meta)
  (:objects
    blue_block brown_block red_block white_block - block
    white_bowl - bowl
    blue_drawer - drawer
    eraser ladle spatula water_cup - item
    rack - rack
    table - surface)
  (:init
    (clean table)
    (drawer_closed blue_drawer)
    (full water_cup)
    (hand_free)
    (inside eraser blue_drawer)
    (inside ladle blue_drawer)
    (is_clear blue_block)
    (is_clear red_block)
    (is_clear white_block)
    (on_rack white_bowl rack)
    (on_table blue_block)
    (on_table brown_block)
    (on_table red_block)
    (on_table spatula)
    (on_table water_cup)
    (on_top_of white_block brown_block))
  (:goal (and
    (full white_bowl)
    (on_rack water_cup rack)
    (on_table blue_block)
    (on_table eraser)
    (on_table red_block)
    (on_table white_block)
    (on_top_of brown_block blue_block)
    (stirred white_bowl))))
