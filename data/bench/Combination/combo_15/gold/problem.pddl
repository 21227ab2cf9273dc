(define (problem combo-15)
  (:domain meta)
  (:objects
    blue_block purple_block red_block - block
    blue_bowl - bowl
    cutting_board eraser paper_box potato salt_shaker - item
    white_pot_lid - lid
    white_pot - pot
    rack - rack
    middle_spot right_corner - spot
    table - surface)
  (:init
    (at paper_box right_corner)
    (clean table)
    (hand_free)
    (inside_pot potato white_pot)
    (inside_pot salt_shaker white_pot)
    (is_clear purple_block)
    (lid_on white_pot_lid white_pot)
    (on_rack blue_bowl rack)
    (on_rack cutting_board rack)
    (on_table blue_block)
    (on_table eraser)
    (on_top_of purple_block red_block)
    (on_top_of red_block blue_block))
  (:goal (and
    (at paper_box middle_spot)
    (in_bowl blue_block blue_bowl)
    (in_bowl potato blue_bowl)
    (on_table cutting_board))))
