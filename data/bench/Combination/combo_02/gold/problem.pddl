(define (problem combo-02)
  (:domain meta)
  (:objects
    blue_block brown_block white_block - block
    crate cutting_board knife potato - item
    blue_pot_lid - lid
    blue_pot - pot
    rack - rack
    left_corner right_corner - spot
    table - surface)
  (:init
    (at crate right_corner)
    (clean table)
    (hand_free)
    (is_clear blue_block)
    (is_clear brown_block)
    (is_clear white_block)
    (lid_on blue_pot_lid blue_pot)
    (on_rack cutting_board rack)
    (on_table blue_block)
    (on_table brown_block)
    (on_table knife)
    (on_table potato)
    (on_table white_block))
  (:goal (and
    (at crate left_corner)
    (inside_pot potato blue_pot)
    (on_table blue_block)
    (on_table brown_block)
    (on_table cutting_board)
    (on_top_of white_block blue_block))))
