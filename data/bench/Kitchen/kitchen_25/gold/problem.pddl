(define (problem kitchen-25)
  (:domain meta)
  (:objects
    green_bowl - bowl
    napkin - cloth
    apple cutting_board milk_cup mug tomato - item
    pink_pot_lid - lid
    pink_pot - pot
    rack - rack
    table - surface)
  (:init
    (clean table)
    (flat napkin)
    (full milk_cup)
    (hand_free)
    (inside_pot apple pink_pot)
    (inside_pot mug pink_pot)
    (lid_on pink_pot_lid pink_pot)
    (on_rack cutting_board rack)
    (on_rack milk_cup rack)
    (on_table napkin)
    (on_table tomato))
  (:goal (and
    (full green_bowl)
    (inside_pot tomato pink_pot)
    (lid_on pink_pot_lid pink_pot)
    (on_rack milk_cup rack)
    (on_table cutting_board)
    (scrunched napkin))))
