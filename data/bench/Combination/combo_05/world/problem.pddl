(define (problem combo-05)
  (:domain skills)
  (:objects
    blue_block brown_block green_block - block
    red_bowl - bowl
    orange_drawer - drawer
    corn - food
    brown_pot_lid - lid
    brown_pot - pot
    rack - rack
    table - table
    eraser ladle stapler - tool)
  (:init
    (clear green_block)
    (drawer_closed orange_drawer)
    (hand_free)
    (in_drawer eraser orange_drawer)
    (in_drawer stapler orange_drawer)
    (lid_on brown_pot_lid brown_pot)
    (on_block brown_block blue_block)
    (on_block green_block brown_block)
    (on_rack ladle rack)
    (on_rack red_bowl rack)
    (on_table blue_block table)
    (on_table corn table))
  (:goal (and
    (in_bowl blue_block red_bowl)
    (in_pot corn brown_pot)
    (on_table eraser table))))
