(define (problem kitchen-23)
  (:domain skills)
  (:objects
    orange_bowl purple_bowl - bowl
    towel - cloth
    water_cup - cup
    black_drawer - drawer
    apple banana carrot corn - food
    black_pot_lid yellow_pot_lid - lid
    black_pot yellow_pot - pot
    rack - rack
    counter - surface
    table - table)
  (:init
    (dirty counter)
    (drawer_closed black_drawer)
    (flat towel)
    (full water_cup)
    (hand_free)
    (in_drawer apple black_drawer)
    (in_drawer towel black_drawer)
    (in_pot carrot yellow_pot)
    (lid_on black_pot_lid black_pot)
    (lid_on yellow_pot_lid yellow_pot)
    (on_rack orange_bowl rack)
    (on_rack purple_bowl rack)
    (on_table banana table)
    (on_table corn table)
    (on_table water_cup table))
  (:goal (and
    (clean counter)
    (filled purple_bowl)
    (in_bowl carrot orange_bowl)
    (in_pot corn black_pot)
    (lid_on black_pot_lid black_pot)
    (on_rack water_cup rack))))
