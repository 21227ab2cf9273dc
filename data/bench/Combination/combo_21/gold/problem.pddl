(define (problem combo-21)
  (:domain meta)
  (:objects
    blue_block pink_block red_block - block
    red_bowl yellow_bowl - bowl
    red_drawer - drawer
    egg ruler spoon stapler - item
    blue_pot_lid - lid
    blue_pot - pot
    rack - rack
    table - surface)
  (:init
    (clean table)
    (drawer_closed red_drawer)
    (hand_free)
    (in_bowl ruler red_bowl)
    (inside_pot egg blue_pot)
    (is_clear pink_block)
    (lid_on blue_pot_lid blue_pot)
    (on_rack red_bowl rack)
    (on_rack yellow_bowl rack)
    (on_table red_block)
    (on_table spoon)
    (on_table stapler)
    (on_top_of blue_block red_block)
    (on_top_of pink_block blue_block))
  (:goal (and
    (drawer_closed red_drawer)
    (in_bowl egg yellow_bowl)
    (inside stapler red_drawer)
    (on_table blue_block)
    (on_table pink_block)
    (on_top_of red_block blue_block)
    (stirred red_bowl))))
