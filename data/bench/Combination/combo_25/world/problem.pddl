(define (problem combo-25)
  (:domain skills)
  (:objects
    blue_block green_block red_block - block
    notebook - book
    orange_bowl - bowl
    towel - cloth
    yellow_drawer - drawer
    egg - food
    lid - lid
    pot - pot
    rack - rack
    table - table
    pen - tool
    spoon - utensil)
  (:init
    (clear blue_block)
    (dirty table)
    (drawer_closed yellow_drawer)
    (flat towel)
    (hand_free)
    (in_drawer notebook yellow_drawer)
    (in_drawer towel yellow_drawer)
    (in_pot egg pot)
    (lid_on lid pot)
    (on_block blue_block green_block)
    (on_block green_block red_block)
    (on_rack orange_bowl rack)
    (on_table pen table)
    (on_table red_block table)
    (on_table spoon table))
  (:goal (and
    (clean table)
    (drawer_closed yellow_drawer)
    (in_bowl egg orange_bowl)
    (in_drawer pen yellow_drawer)
    (in_drawer towel yellow_drawer)
    (on_block green_block blue_block)
    (on_block red_block green_block)
    (on_table blue_block table)
    (on_table notebook table)
    (stirred orange_bowl))))
