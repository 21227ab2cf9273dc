(define (problem kitchen-04)
  (:domain skills)
  (:objects
    yellow_bowl - bowl
    cloth - cloth
    egg - food
    yellow_pot_lid - lid
    yellow_pot - pot
    rack - rack
    counter - surface
    table - table
    cutting_board salt_shaker - tool)
  (:init
    (dirty counter)
    (flat cloth)
    (hand_free)
    (in_pot egg yellow_pot)
    (lid_on yellow_pot_lid yellow_pot)
    (on_rack cutting_board rack)
    (on_rack salt_shaker rack)
    (on_rack yellow_bowl rack)
    (on_table cloth table))
  (:goal (and
    (clean counter)
    (in_bowl egg yellow_bowl)
    (on_table cutting_board table))))
