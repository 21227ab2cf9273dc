(define (problem combo-07)
  (:domain meta)
  (:objects
    blue_block red_block white_block - block
    brown_bowl green_bowl - bowl
    cloth - cloth
    milk_cup salt_shaker whisk - item
    rack - rack
    table - surface)
  (:init
    (dirty table)
    (flat cloth)
    (full milk_cup)
    (hand_free)
    (is_clear white_block)
    (on_rack brown_bowl rack)
    (on_rack green_bowl rack)
    (on_rack milk_cup rack)
    (on_table cloth)
    (on_table red_block)
    (on_table salt_shaker)
    (on_table whisk)
    (on_top_of blue_block red_block)
    (on_top_of white_block blue_block))
  (:goal (and
    (clean table)
    (full brown_bowl)
    (in_bowl red_block green_bowl)
    (on_rack milk_cup rack)
    (stirred green_bowl))))
