(define (problem kitchen-23)
  (:domain meta)
  (:objects
    orange_bowl purple_bowl - bowl
    towel - cloth
    black_drawer - drawer
    apple banana carrot corn water_cup - item
    black_pot_lid yellow_pot_lid - lid
    black_pot yellow_pot - pot
    rack - rack
    counter table - surface)
  (:init
    (clean table)
    (dirty counter)
    (drawer_closed black_drawer)
    (flat towel)
    (full water_cup)
    (hand_free)
    (inside apple black_drawer)
    (inside towel black_drawer)
    (inside_pot carrot yellow_pot)
    (lid_on black_pot_lid black_pot)
    (lid_on yellow_pot_lid yellow_pot)
    (on_rack orange_bowl rack)
    (on_rack purple_bowl rack)
    (on_table banana)
    (on_table corn)
    (on_table water_cup))
  (:goal (and
    (clean counter)
    (full purple_bowl)
    (in_bowl carrot orange_bowl)
    (inside_pot corn black_pot)
    (lid_on black_pot_lid black_pot)
    (on_rack water_cup rack))))
