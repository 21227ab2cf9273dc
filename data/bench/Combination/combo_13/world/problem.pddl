(define (problem combo-13)
  (:domain skills)
  (:objects
    black_block blue_block orange_block pink_block - block
    purple_bowl white_bowl - bowl
    crate - box
    white_drawer - drawer
    egg - food
    green_pot_lid - lid
    green_pot - pot
    rack - rack
    left_corner right_corner - spot
    table - table
    ruler - tool
    spoon - utensil)
  (:init
    (at crate left_corner)
    (clear black_block)
    (clear orange_block)
    (drawer_closed white_drawer)
    (hand_free)
    (in_drawer ruler white_drawer)
    (in_drawer spoon white_drawer)
    (in_pot egg green_pot)
    (lid_on green_pot_lid green_pot)
    (on_block blue_block pink_block)
    (on_block orange_block blue_block)
    (on_rack purple_bowl rack)
    (on_rack white_bowl rack)
    (on_table black_block table)
    (on_table pink_block table))
  (:goal (and
    (at crate right_corner)
    (in_bowl egg white_bowl)
    (on_block black_block blue_block)
    (on_block orange_block black_block)
    (on_block pink_block orange_block)
    (on_table blue_block table)
    (stirred purple_bowl))))
