(define (problem kitchen-25)
  (:domain skills)
  (:objects
    green_bowl - bowl
    napkin - cloth
    milk_cup mug - cup
    apple tomato - food
    pink_pot_lid - lid
    pink_pot - pot
    rack - rack
    table - table
    cutting_board - tool)
  (:init
    (flat napkin)
    (full milk_cup)
    (hand_free)
    (in_pot apple pink_pot)
    (in_pot mug pink_pot)
    (lid_on pink_pot_lid pink_pot)
    (on_rack cutting_board rack)
    (on_rack milk_cup rack)
    (on_table napkin table)
    (on_table tomato table))
  (:goal (and
    (filled green_bowl)
    (in_pot tomato pink_pot)
    (lid_on pink_pot_lid pink_pot)
    (on_rack milk_cup rack)
    (on_table cutting_board table)
    (scrunched napkin))))
