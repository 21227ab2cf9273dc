(define (problem combo-02)
  (:domain skills)
  (:objects
    blue_block brown_block white_block - block
    crate - box
    potato - food
    blue_pot_lid - lid
    blue_pot - pot
    rack - rack
    left_corner right_corner - spot
    table - table
    cutting_board knife - tool)
  (:init
    (at crate right_corner)
    (clear blue_block)
    (clear brown_block)
    (clear white_block)
    (hand_free)
    (lid_on blue_pot_lid blue_pot)
    (on_rack cutting_board rack)
    (on_table blue_block table)
    (on_table brown_block table)
    (on_table knife table)
    (on_table potato table)
    (on_table white_block table))
  (:goal (and
    (at crate left_corner)
    (in_pot potato blue_pot)
    (on_block white_block blue_block)
    (on_table blue_block table)
    (on_table brown_block table)
    (on_table cutting_board table))))
