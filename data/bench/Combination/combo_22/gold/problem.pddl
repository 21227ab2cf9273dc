(define (problem combo-22)
  (:domain meta)
  (:objects
    black_block blue_block green_block red_block - block
    pink_bowl - bowl
    red_drawer - drawer
    knife milk_cup notebook ruler - item
    rack - rack
    table - surface)
  (:init
    (clean table)
    (drawer_closed red_drawer)
    (full milk_cup)
    (hand_free)
    (in_bowl ruler pink_bowl)
    (is_clear black_block)
    (is_clear green_block)
    (is_clear red_block)
    (on_rack milk_cup rack)
    (on_rack pink_bowl rack)
    (on_table blue_block)
    (on_table green_block)
    (on_table knife)
    (on_table notebook)
    (on_table red_block)
    (on_top_of black_block blue_block))
  (:goal (and
    (full pink_bowl)
    (inside notebook red_drawer)
    (on_rack milk_cup rack)
    (on_table green_block)
    (on_top_of black_block red_block)
    (on_top_of blue_block black_block)
    (on_top_of red_block green_block))))
