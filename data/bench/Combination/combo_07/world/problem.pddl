(define (problem combo-07)
  (:domain skills)
  (:objects
    blue_block red_block white_block - block
    brown_bowl green_bowl - bowl
    cloth - cloth
    milk_cup - cup
    rack - rack
    table - table
    salt_shaker - tool
    whisk - utensil)
  (:init
    (clear white_block)
    (dirty table)
    (flat cloth)
    (full milk_cup)
    (hand_free)
    (on_block blue_block red_block)
    (on_block white_block blue_block)
    (on_rack brown_bowl rack)
    (on_rack green_bowl rack)
    (on_rack milk_cup rack)
    (on_table cloth table)
    (on_table red_block table)
    (on_table salt_shaker table)
    (on_table whisk table))
  (:goal (and
    (clean table)
    (filled brown_bowl)
    (in_bowl red_block green_bowl)
    (on_rack milk_cup rack)
    (stirred green_bowl))))
