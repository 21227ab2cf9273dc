(define (problem combo-21)
  (:domain skills)
  (:objects
    blue_block pink_block red_block - block
    red_bowl yellow_bowl - bowl
    red_drawer - drawer
    egg - food
    blue_pot_lid - lid
    blue_pot - pot
    rack - rack
    table - table
    ruler stapler - tool
    spoon - utensil)
  (:init
    (clear pink_block)
    (drawer_closed red_drawer)
    (hand_free)
    (in_bowl ruler red_bowl)
    (in_pot egg blue_pot)
    (lid_on blue_pot_lid blue_pot)
    (on_block blue_block red_block)
    (on_block pink_block blue_block)
    (on_rack red_bowl rack)
    (on_rack yellow_bowl rack)
    (on_table red_block table)
    (on_table spoon table)
    (on_table stapler table))
  (:goal (and
    (drawer_closed red_drawer)
    (in_bowl egg yellow_bowl)
    (in_drawer stapler red_drawer)
    (on_block red_block blue_block)
    (on_table blue_block table)
    (on_table pink_block table)
    (stirred red_bowl))))
