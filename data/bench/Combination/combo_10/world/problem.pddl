(define (problem combo-10)
  (:domain skills)
  (:objects
    green_block red_block yellow_block - block
    blue_bowl - bowl
    crate - box
    corn - food
    green_pot_lid - lid
    green_pot - pot
    rack - rack
    middle_spot right_corner - spot
    table - table
    ladle scissors - tool)
  (:init
    (at crate middle_spot)
    (clear green_block)
    (hand_free)
    (in_bowl scissors blue_bowl)
    (in_pot corn green_pot)
    (lid_on green_pot_lid green_pot)
    (on_block green_block red_block)
    (on_block red_block yellow_block)
    (on_rack blue_bowl rack)
    (on_table ladle table)
    (on_table yellow_block table))
  (:goal (and
    (at crate right_corner)
    (in_bowl corn blue_bowl)
    (on_block red_block yellow_block)
    (on_table green_block table)
    (on_table yellow_block table))))
