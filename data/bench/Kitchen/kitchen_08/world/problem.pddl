(define (problem kitchen-08)
  (:domain skills)
  (:objects
    tea_towel - cloth
    glass - cup
    apple onion - food
    red_pot_lid - lid
    red_pot - pot
    rack - rack
    table - table)
  (:init
    (flat tea_towel)
    (hand_free)
    (lid_on red_pot_lid red_pot)
    (on_table apple table)
    (on_table glass table)
    (on_table onion table)
    (on_table tea_towel table))
  (:goal (and
    (folded tea_towel)
    (in_pot onion red_pot)
    (lid_on red_pot_lid red_pot)
    (on_rack glass rack))))
