(define (problem combo-22)
  (:domain skills)
  (:objects
    black_block blue_block green_block red_block - block
    notebook - book
    pink_bowl - bowl
    milk_cup - cup
    red_drawer - drawer
    rack - rack
    table - table
    knife ruler - tool)
  (:init
    (clear black_block)
    (clear green_block)
    (clear red_block)
    (drawer_closed red_drawer)
    (full milk_cup)
    (hand_free)
    (in_bowl ruler pink_bowl)
    (on_block black_block blue_block)
    (on_rack milk_cup rack)
    (on_rack pink_bowl rack)
    (on_table blue_block table)
    (on_table green_block table)
    (on_table knife table)
    (on_table notebook table)
    (on_table red_block table))
  (:goal (and
    (filled pink_bowl)
    (in_drawer notebook red_drawer)
    (on_block black_block red_block)
    (on_block blue_block black_block)
    (on_block red_block green_block)
    (on_rack milk_cup rack)
    (on_table green_block table))))
