(define (problem combo-25)
  (:domain meta)
  (:objects
    blue_block green_block red_block - block
    orange_bowl - bowl
    towel - cloth
    yellow_drawer - drawer
    egg notebook pen spoon - item
    lid - lid
    pot - pot
    rack - rack
    table - surface)
  (:init
    (dirty table)
    (drawer_closed yellow_drawer)
    (flat towel)
    (hand_free)
    (inside notebook yellow_drawer)
    (inside towel yellow_drawer)
    (inside_pot egg pot)
    (is_clear blue_block)
    (lid_on lid pot)
    (on_rack orange_bowl rack)
    (on_table pen)
    (on_table red_block)
    (on_table spoon)
    (on_top_of blue_block green_block)
    (on_top_of green_block red_block))
  (:goal (and
    (clean table)
    (drawer_closed yellow_drawer)
    (in_bowl egg orange_bowl)
    (inside pen yellow_drawer)
    (inside towel yellow_drawer)
    (on_table blue_block)
    (on_table notebook)
    (on_top_of green_block blue_block)
    (on_top_of red_block green_block)
    (stirred orange_bowl))))
