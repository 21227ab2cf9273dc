(define (problem combo-08)
  (:domain meta)
  (:objects
    orange_block purple_block white_block - block
    white_bowl - bowl
    yellow_drawer - drawer
    form invoice letter onion salt_shaker - item
    red_pot_lid - lid
    red_pot - pot
    rack - rack
    table - surface)
  (:init
    (clean table)
    (drawer_closed yellow_drawer)
    (hand_free)
    (is_clear white_block)
    (lid_on red_pot_lid red_pot)
    (on_rack salt_shaker rack)
    (on_rack white_bowl rack)
    (on_table form)
    (on_table invoice)
    (on_table letter)
    (on_table onion)
    (on_table orange_block)
    (on_top_of purple_block orange_block)
    (on_top_of white_block purple_block))
  (:goal (and
    (drawer_closed yellow_drawer)
    (in_bowl orange_block white_bowl)
    (inside form yellow_drawer)
    (inside invoice yellow_drawer)
    (inside letter yellow_drawer)
    (inside_pot onion red_pot))))
