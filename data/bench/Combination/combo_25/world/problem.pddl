(define (problem combo-25)
  (:domain skills)
  (:objects
    green_block orange_block purple_block white_block - block
    black_drawer - drawer
    corn - food
    red_pot_lid - lid
    red_pot - pot
    table - table
    ladle pen tape - tool)
  (:init
    (clear purple_block)
    (clear white_block)
    (drawer_closed black_drawer)
    (hand_free)
    (in_drawer pen black_drawer)
    (in_drawer tape black_drawer)
    (lid_on red_pot_lid red_pot)
    (on_block orange_block green_block)
    (on_block white_block orange_block)
    (on_table corn table)
    (on_table green_block table)
    (on_table ladle table)
    (on_table purple_block table))
  (:goal (and
    (in_pot corn red_pot)
    (lid_on red_pot_lid red_pot)
    (on_block orange_block white_block)
    (on_block purple_block orange_block)
    (on_block white_block green_block)
    (on_table green_block table)
    (on_table tape table))))
