(define (problem kitchen-02)
  (:domain meta)
  (:objects
    green_bowl yellow_bowl - bowl
    tissue - cloth
    banana juice_cup mug spatula tomato - item
    blue_pot_lid - lid
    blue_pot - pot
    rack - rack
    table - surface)
  (:init
    (clean table)
    (flat tissue)
    (full juice_cup)
    (hand_free)
    (inside_pot mug blue_pot)
    (inside_pot tomato blue_pot)
    (lid_on blue_pot_lid blue_pot)
    (on_rack banana rack)
    (on_rack green_bowl rack)
    (on_rack juice_cup rack)
    (on_rack yellow_bowl rack)
    (on_table spatula)
    (on_table tissue))
  (:goal (and
    (full green_bowl)
    (in_bowl tomato yellow_bowl)
    (on_rack juice_cup rack)
    (scrunched tissue)
    (stirred yellow_bowl))))
