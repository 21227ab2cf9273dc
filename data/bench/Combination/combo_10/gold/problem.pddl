(define (problem combo-10)
  (:domain meta)
  (:objects
    green_block red_block yellow_block - block
    blue_bowl - bowl
    corn crate ladle scissors - item
    green_pot_lid - lid
    green_pot - pot
    rack - rack
    middle_spot right_corner - spot
    table - surface)
  (:init
    (at crate middle_spot)
    (clean table)
    (hand_free)
    (in_bowl scissors blue_bowl)
    (inside_pot corn green_pot)
    (is_clear green_block)
    (lid_on green_pot_lid green_pot)
    (on_rack blue_bowl rack)
    (on_table ladle)
    (on_table yellow_block)
    (on_top_of green_block red_block)
    (on_top_of red_block yellow_block))
  (:goal (and
    (at crate right_corner)
    (in_bowl corn blue_bowl)
    (on_table green_block)
    (on_table yellow_block)
    (on_top_of red_block yellow_block))))
