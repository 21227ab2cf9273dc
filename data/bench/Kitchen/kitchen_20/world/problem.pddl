(define (problem kitchen-20)
  (:domain skills)
  (:objects
    blue_bowl - bowl
    glass milk_cup - cup
    apple egg - food
    pink_pot_lid - lid
    pink_pot - pot
    rack - rack
    table - table
    knife - tool)
  (:init
    (full milk_cup)
    (hand_free)
    (in_bowl apple blue_bowl)
    (in_bowl knife blue_bowl)
    (lid_on pink_pot_lid pink_pot)
    (on_rack blue_bowl rack)
    (on_table egg table)
    (on_table glass table)
    (on_table milk_cup table))
  (:goal (and
    (filled blue_bowl)
    (in_pot egg pink_pot)
    (on_rack glass rack)
    (on_rack milk_cup rack))))
