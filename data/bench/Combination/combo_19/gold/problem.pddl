(define (problem combo-19)
  (:domain meta)
  (:objects
    black_block green_block white_block - block
    orange_bowl - bowl
    corn crate eraser potato - item
    pink_pot_lid - lid
    pink_pot - pot
    rack - rack
    left_corner middle_spot - spot
    table - surface)
  (:init
    (at crate middle_spot)
    (clean table)
    (hand_free)
    (inside_pot corn pink_pot)
    (inside_pot eraser pink_pot)
    (is_clear white_block)
    (lid_on pink_pot_lid pink_pot)
    (on_rack orange_bowl rack)
    (on_table green_block)
    (on_table potato)
    (on_top_of black_block green_block)
    (on_top_of white_block black_block))
  (:goal (and
    (at crate left_corner)
    (in_bowl corn orange_bowl)
    (inside_pot potato pink_pot)
    (lid_on pink_pot_lid pink_pot)
    (on_table black_block)
    (on_table green_block)
    (on_table white_block))))
