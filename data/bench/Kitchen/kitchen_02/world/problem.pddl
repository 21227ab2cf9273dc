(define (problem kitchen-02)
  (:domain skills)
  (:objects
    green_bowl yellow_bowl - bowl
    tissue - cloth
    juice_cup mug - cup
    banana tomato - food
    blue_pot_lid - lid
    blue_pot - pot
    rack - rack
    table - table
    spatula - utensil)
  (:init
    (flat tissue)
    (full juice_cup)
    (hand_free)
    (in_pot mug blue_pot)
    (in_pot tomato blue_pot)
    (lid_on blue_pot_lid blue_pot)
    (on_rack banana rack)
    (on_rack green_bowl rack)
    (on_rack juice_cup rack)
    (on_rack yellow_bowl rack)
    (on_table spatula table)
    (on_table tissue table))
  (:goal (and
    (filled green_bowl)
    (in_bowl tomato yellow_bowl)
    (on_rack juice_cup rack)
    (scrunched tissue)
    (stirred yellow_bowl))))
