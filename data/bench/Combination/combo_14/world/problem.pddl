(define (problem combo-14)
  (:domain skills)
  (:objects
    black_block blue_block green_block yellow_block - block
    white_bowl - bowl
    tea_towel - cloth
    juice_cup - cup
    rack - rack
    table - table
    knife - tool)
  (:init
    (clear blue_block)
    (clear green_block)
    (clear yellow_block)
    (flat tea_towel)
    (full juice_cup)
    (hand_free)
    (in_bowl knife white_bowl)
    (on_block blue_block black_block)
    (on_rack white_bowl rack)
    (on_table black_block table)
    (on_table green_block table)
    (on_table juice_cup table)
    (on_table tea_towel table)
    (on_table yellow_block table))
  (:goal (and
    (filled white_bowl)
    (folded tea_towel)
    (on_block black_block yellow_block)
    (on_block green_block blue_block)
    (on_table blue_block table)
    (on_table yellow_block table))))
