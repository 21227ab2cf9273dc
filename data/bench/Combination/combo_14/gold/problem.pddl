(define (problem combo-14)
  (:domain meta)
  (:objects
    black_block blue_block green_block yellow_block - block
    white_bowl - bowl
    tea_towel - cloth
    juice_cup knife - item
    rack - rack
    table - surface)
  (:init
    (clean table)
    (flat tea_towel)
    (full juice_cup)
    (hand_free)
    (in_bowl knife white_bowl)
    (is_clear blue_block)
    (is_clear green_block)
    (is_clear yellow_block)
    (on_rack white_bowl rack)
    (on_table black_block)
    (on_table green_block)
    (on_table juice_cup)
    (on_table tea_towel)
    (on_table yellow_block)
    (on_top_of blue_block black_block))
  (:goal (and
    (folded tea_towel)
    (full white_bowl)
    (on_table blue_block)
    (on_table yellow_block)
    (on_top_of black_block yellow_block)
    (on_top_of green_block blue_block))))
