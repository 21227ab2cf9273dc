(define (problem kitchen-24)
  (:domain meta)
  (:objects
    black_bowl pink_bowl - bowl
    cloth - cloth
    green_drawer - drawer
    apple juice_cup onion spoon - item
    yellow_pot_lid - lid
    yellow_pot - pot
    rack - rack
    counter table - surface)
  (:init
    (clean table)
    (dirty counter)
    (drawer_closed green_drawer)
    (flat cloth)
    (full juice_cup)
    (hand_free)
    (inside apple green_drawer)
    (inside spoon green_drawer)
    (inside_pot onion yellow_pot)
    (lid_on yellow_pot_lid yellow_pot)
    (on_rack black_bowl rack)
    (on_rack pink_bowl rack)
    (on_table cloth)
    (on_table juice_cup))
  (:goal (and
    (clean counter)
    (full pink_bowl)
    (in_bowl onion black_bowl)
    (on_rack juice_cup rack)
    (stirred black_bowl))))
