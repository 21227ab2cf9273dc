(define (problem combo-24)
  (:domain skills)
  (:objects
    blue_block purple_block yellow_block - block
    brown_bowl - bowl
    tea_towel - cloth
    egg - food
    yellow_pot_lid - lid
    yellow_pot - pot
    rack - rack
    table - table
    ruler - tool
    spoon - utensil)
  (:init
    (clear purple_block)
    (flat tea_towel)
    (hand_free)
    (in_pot egg yellow_pot)
    (lid_on yellow_pot_lid yellow_pot)
    (on_block blue_block yellow_block)
    (on_block purple_block blue_block)
    (on_rack brown_bowl rack)
    (on_rack ruler rack)
    (on_table spoon table)
    (on_table tea_towel table)
    (on_table yellow_block table))
  (:goal (and
    (folded tea_towel)
    (in_bowl egg brown_bowl)
    (in_bowl yellow_block brown_bowl)
    (stirred brown_bowl))))
