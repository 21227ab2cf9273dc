(define (problem combo-25)
  (:domain meta)
  (:objects
    green_block orange_block purple_block white_block - block
    black_drawer - drawer
    corn ladle pen tape - item
    red_pot_lid - lid
    red_pot - pot
    table - surface)
  (:init
    (clean table)
    (drawer_closed black_drawer)
    (hand_free)
    (inside pen black_drawer)
    (inside tape black_drawer)
    (is_clear purple_block)
    (is_clear white_block)
    (lid_on red_pot_lid red_pot)
    (on_table corn)
    (on_table green_block)
    (on_table ladle)
    (on_table purple_block)
    (on_top_of orange_block green_block)
    (on_top_of white_block orange_block))
  (:goal (and
    (inside_pot corn red_pot)
    (lid_on red_pot_lid red_pot)
    (on_table green_block)
    (on_table tape)
    (on_top_of orange_block white_block)
    (on_top_of purple_block orange_block)
    (on_top_of white_block green_block))))
