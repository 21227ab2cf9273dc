(define (problem combo-06)
  (:domain meta)
  (:objects
    black_block brown_block red_block - block
    green_bowl - bowl
    white_drawer - drawer
    fork notebook ruler spoon water_cup - item
    rack - rack
    table - surface)
  (:init
    (clean table)
    (drawer_closed white_drawer)
    (full water_cup)
    (hand_free)
    (inside notebook white_drawer)
    (inside spoon white_drawer)
    (is_clear brown_block)
    (on_rack green_bowl rack)
    (on_rack water_cup rack)
    (on_table black_block)
    (on_table fork)
    (on_table ruler)
    (on_top_of brown_block red_block)
    (on_top_of red_block black_block))
  (:goal (and
    (drawer_closed white_drawer)
    (full green_bowl)
    (in_bowl black_block green_bowl)
    (inside ruler white_drawer)
    (stirred green_bowl))))
