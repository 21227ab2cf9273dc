(define (problem combo-19)
  (:domain skills)
  (:objects
    black_block green_block white_block - block
    orange_bowl - bowl
    crate - box
    corn potato - food
    pink_pot_lid - lid
    pink_pot - pot
    rack - rack
    left_corner middle_spot - spot
    table - table
    eraser - tool)
  (:init
    (at crate middle_spot)
    (clear white_block)
    (hand_free)
    (in_pot corn pink_pot)
    (in_pot eraser pink_pot)
    (lid_on pink_pot_lid pink_pot)
    (on_block black_block green_block)
    (on_block white_block black_block)
    (on_rack orange_bowl rack)
    (on_table green_block table)
    (on_table potato table))
  (:goal (and
    (at crate left_corner)
    (in_bowl corn orange_bowl)
    (in_pot potato pink_pot)
    (lid_on pink_pot_lid pink_pot)
    (on_table black_block table)
    (on_table green_block table)
    (on_table white_block table))))
