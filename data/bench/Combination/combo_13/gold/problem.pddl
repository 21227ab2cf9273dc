(define (problem combo-13)
  (:domain meta)
  (:objects
    black_block blue_block orange_block pink_block - block
    purple_bowl white_bowl - bowl
    white_drawer - drawer
    crate egg ruler spoon - item
    green_pot_lid - lid
    green_pot - pot
    rack - rack
    left_corner right_corner - spot
    table - surface)
  (:init
    (at crate left_corner)
    (clean table)
    (drawer_closed white_drawer)
    (hand_free)
    (inside ruler white_drawer)
    (inside spoon white_drawer)
    (inside_pot egg green_pot)
    (is_clear black_block)
    (is_clear orange_block)
    (lid_on green_pot_lid green_pot)
    (on_rack purple_bowl rack)
    (on_rack white_bowl rack)
    (on_table black_block)
    (on_table pink_block)
    (on_top_of blue_block pink_block)
    (on_top_of orange_block blue_block))
  (:goal (and
    (at crate right_corner)
    (in_bowl egg white_bowl)
    (on_table blue_block)
    (on_top_of black_block blue_block)
    (on_top_of orange_block black_block)
    (on_top_of pink_block orange_block)
    (stirred purple_bowl))))
