(define (problem combo-08)
  (:domain skills)
  (:objects
    orange_block purple_block white_block - block
    white_bowl - bowl
    form invoice letter - document
    yellow_drawer - drawer
    onion - food
    red_pot_lid - lid
    red_pot - pot
    rack - rack
    table - table
    salt_shaker - tool)
  (:init
    (clear white_block)
    (drawer_closed yellow_drawer)
    (hand_free)
    (lid_on red_pot_lid red_pot)
    (on_block purple_block orange_block)
    (on_block white_block purple_block)
    (on_rack salt_shaker rack)
    (on_rack white_bowl rack)
    (on_table form table)
    (on_table invoice table)
    (on_table letter table)
    (on_table onion table)
    (on_table orange_block table))
  (:goal (and
    (drawer_closed yellow_drawer)
    (in_bowl orange_block white_bowl)
    (in_drawer form yellow_drawer)
    (in_drawer invoice yellow_drawer)
    (in_drawer letter yellow_drawer)
    (in_pot onion red_pot))))
