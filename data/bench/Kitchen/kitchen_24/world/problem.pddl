(define (problem kitchen-24)
  (:domain skills)
  (:objects
    black_bowl pink_bowl - bowl
    cloth - cloth
    juice_cup - cup
    green_drawer - drawer
    apple onion - food
    yellow_pot_lid - lid
    yellow_pot - pot
    rack - rack
    counter - surface
    table - table
    spoon - utensil)
  (:init
    (dirty counter)
    (drawer_closed green_drawer)
    (flat cloth)
    (full juice_cup)
    (hand_free)
    (in_drawer apple green_drawer)
    (in_drawer spoon green_drawer)
    (in_pot onion yellow_pot)
    (lid_on yellow_pot_lid yellow_pot)
    (on_rack black_bowl rack)
    (on_rack pink_bowl rack)
    (on_table cloth table)
    (on_table juice_cup table))
  (:goal (and
    (clean counter)
    (filled pink_bowl)
    (in_bowl onion black_bowl)
    (on_rack juice_cup rack)
    (stirred black_bowl))))
