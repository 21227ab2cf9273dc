(define (problem kitchen-08)
  (:domain meta)
  (:objects
    tea_towel - cloth
    apple glass onion - item
    red_pot_lid - lid
    red_pot - pot
    rack - rack
    table - surface)
  (:init
    (clean table)
    (flat tea_towel)
    (hand_free)
    (lid_on red_pot_lid red_pot)
    (on_table apple)
    (on_table glass)
    (on_table onion)
    (on_table tea_towel))
  (:goal (and
    (folded tea_towel)
    (inside_pot onion red_pot)
    (lid_on red_pot_lid red_pot)
    (on_rack glass rack))))
