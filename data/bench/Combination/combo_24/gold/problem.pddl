(define (problem combo-24)
  (:domain meta)
  (:objects
    blue_block purple_block yellow_block - block
    brown_bowl - bowl
    tea_towel - cloth
    egg ruler spoon - item
    yellow_pot_lid - lid
    yellow_pot - pot
    rack - rack
    table - surface)
  (:init
    (clean table)
    (flat tea_towel)
    (hand_free)
    (inside_pot egg yellow_pot)
    (is_clear purple_block)
    (lid_on yellow_pot_lid yellow_pot)
    (on_rack brown_bowl rack)
    (on_rack ruler rack)
    (on_table spoon)
    (on_table tea_towel)
    (on_table yellow_block)
    (on_top_of blue_block yellow_block)
    (on_top_of purple_block blue_block))
  (:goal (and
    (folded tea_towel)
    (in_bowl egg brown_bowl)
    (in_bowl yellow_block brown_bowl)
    (stirred brown_bowl))))
