(define (problem combo-05)
  (:domain meta)
  (:objects
    blue_block brown_block green_block - block
    red_bowl - bowl
    orange_drawer - drawer
    corn eraser ladle stapler - item
    brown_pot_lid - lid
    brown_pot - pot
    rack - rack
    table - surface)
  (:init
    (clean table)
    (drawer_closed orange_drawer)
    (hand_free)
    (inside eraser orange_drawer)
    (inside stapler orange_drawer)
    (is_clear green_block)
    (lid_on brown_pot_lid brown_pot)
    (on_rack ladle rack)
    (on_rack red_bowl rack)
    (on_table blue_block)
    (on_table corn)
    (on_top_of brown_block blue_block)
    (on_top_of green_block brown_block))
  (:goal (and
    (in_bowl blue_block red_bowl)
    (inside_pot corn brown_pot)
    (on_table eraser))))
