(define (problem combo-15)
  (:domain skills)
  (:objects
    blue_block purple_block red_block - block
    blue_bowl - bowl
    paper_box - box
    potato - food
    white_pot_lid - lid
    white_pot - pot
    rack - rack
    middle_spot right_corner - spot
    table - table
    cutting_board eraser salt_shaker - tool)
  (:init
    (at paper_box right_corner)
    (clear purple_block)
    (hand_free)
    (in_pot potato white_pot)
    (in_pot salt_shaker white_pot)
    (lid_on white_pot_lid white_pot)
    (on_block purple_block red_block)
    (on_block red_block blue_block)
    (on_rack blue_bowl rack)
    (on_rack cutting_board rack)
    (on_table blue_block table)
    (on_table eraser table))
  (:goal (and
    (at paper_box middle_spot)
    (in_bowl blue_block blue_bowl)
    (in_bowl potato blue_bowl)
    (on_table cutting_board table))))
