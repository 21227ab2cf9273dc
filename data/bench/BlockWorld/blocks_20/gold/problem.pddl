(define (problem blocks-20)
  (:domain meta)
  (:objects
    green_block orange_block purple_block red_block white_block - block
    pink_drawer - drawer
    mug - item
    table - surface)
  (:init
    (clean table)
    (drawer_closed pink_drawer)
    (hand_free)
    (inside mug pink_drawer)
    (inside orange_block pink_drawer)
    (inside white_block pink_drawer)
    (is_clear green_block)
    (is_clear red_block)
    (on_table green_block)
    (on_table purple_block)
    (on_top_of red_block purple_block))
  (:goal (and
    (on_table red_block)
    (on_top_of green_block purple_block)
    (on_top_of orange_block green_block)
    (on_top_of purple_block white_block)
    (on_top_of white_block red_block))))
