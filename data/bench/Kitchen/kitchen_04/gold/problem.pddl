(define (problem kitchen-04)
  (:domain meta)
  (:objects
    yellow_bowl - bowl
    cloth - cloth
    cutting_board egg salt_shaker - item
    yellow_pot_lid - lid
    yellow_pot - pot
    rack - rack
    counter table - surface)
  (:init
    (clean table)
    (dirty counter)
    (flat cloth)
    (hand_free)
    (inside_pot egg yellow_pot)
    (lid_on yellow_pot_lid yellow_pot)
    (on_rack cutting_board rack)
    (on_rack salt_shaker rack)
    (on_rack yellow_bowl rack)
    (on_table cloth))
  (:goal (and
    (clean counter)
    (in_bowl egg yellow_bowl)
    (on_table cutting_board))))
