(define (problem kitchen-25)
  (:domain skills)
  (:objects
    white_bowl - bowl
    sponge - cloth
    milk_cup - cup
    cutlery_drawer - drawer
    carrot corn potato - food
    small_lid soup_lid - lid
    small_pot soup_pot - pot
    rack - rack
    counter - surface
    table - table
    knife - tool
    spoon - utensil)
  (:init
    (dirty counter)
    (drawer_closed cutlery_drawer)
    (flat sponge)
    (full milk_cup)
    (hand_free)
    (in_drawer sponge cutlery_drawer)
    (in_drawer spoon cutlery_drawer)
    (in_pot corn small_pot)
    (lid_on small_lid small_pot)
    (lid_on soup_lid soup_pot)
    (on_rack milk_cup rack)
    (on_rack white_bowl rack)
    (on_table carrot table)
    (on_table knife table)
    (on_table potato table))
  (:goal (and
    (clean counter)
    (drawer_closed cutlery_drawer)
    (filled white_bowl)
    (in_bowl corn white_bowl)
    (in_drawer spoon cutlery_drawer)
    (in_pot carrot soup_pot)
    (in_pot potato soup_pot)
    (lid_on soup_lid soup_pot)
    (on_rack milk_cup rack)
    (stirred white_bowl))))
