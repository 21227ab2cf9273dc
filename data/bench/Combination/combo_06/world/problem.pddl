(define (problem combo-06)
  (:domain skills)
  (:objects
    black_block brown_block red_block - block
    notebook - book
    green_bowl - bowl
    water_cup - cup
    white_drawer - drawer
    rack - rack
    table - table
    fork ruler - tool
    spoon - utensil)
  (:init
    (clear brown_block)
    (drawer_closed white_drawer)
    (full water_cup)
    (hand_free)
    (in_drawer notebook white_drawer)
    (in_drawer spoon white_drawer)
    (on_block brown_block red_block)
    (on_block red_block black_block)
    (on_rack green_bowl rack)
    (on_rack water_cup rack)
    (on_table black_block table)
    (on_table fork table)
    (on_table ruler table))
  (:goal (and
    (drawer_closed white_drawer)
    (filled green_bowl)
    (in_bowl black_block green_bowl)
    (in_drawer ruler white_drawer)
    (stirred green_bowl))))
