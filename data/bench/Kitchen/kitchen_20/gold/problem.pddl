(define (problem kitchen-20)
  (:domain meta)
  (:objects
    blue_bowl - bowl
    apple egg glass knife milk_cup - item
    pink_pot_lid - lid
    pink_pot - pot
    rack - rack
    table - surface)
  (:init
    (clean table)
    (full milk_cup)
    (hand_free)
    (in_bowl apple blue_bowl)
    (in_bowl knife blue_bowl)
    (lid_on pink_pot_lid pink_pot)
    (on_rack blue_bowl rack)
    (on_table egg)
    (on_table glass)
    (on_table milk_cup))
  (:goal (and
    (full blue_bowl)
    (inside_pot egg pink_pot)
    (on_rack glass rack)
    (on_rack milk_cup rack))))
