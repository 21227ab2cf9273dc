(define (problem kitchen-21)
  (:domain meta)
  (:objects
    white_bowl - bowl
    tissue - cloth
    knife onion potato water_cup - item
    pink_pot_lid - lid
    pink_pot - pot
    rack - rack
    table - surface)
  (:init
    (clean table)
    (flat tissue)
    (full water_cup)
    (hand_free)
    (inside_pot onion pink_pot)
    (lid_on pink_pot_lid pink_pot)
    (on_rack knife rack)
    (on_rack water_cup rack)
    (on_rack white_bowl rack)
    (on_table potato)
    (on_table tissue))
  (:goal (and
    (folded tissue)
    (full white_bowl)
    (in_bowl onion white_bowl)
    (inside_pot potato pink_pot))))
