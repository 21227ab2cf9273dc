(define (problem blocks-25)
  (:domain meta)
  (:objects
    blue_block green_block orange_block purple_block red_block white_block yellow_block - block
    wooden_drawer - drawer
    mug - item
    table - surface)
  (:init
    (clean table)
    (drawer_closed wooden_drawer)
    (hand_free)
    (inside white_block wooden_drawer)
    (is_clear purple_block)
    (on_table mug)
    (on_table red_block)
    (on_top_of blue_block red_block)
    (on_top_of green_block blue_block)
    (on_top_of orange_block yellow_block)
    (on_top_of purple_block orange_block)
    (on_top_of yellow_block green_block))
  (:goal (and
    (drawer_closed wooden_drawer)
    (on_table purple_block)
    (on_top_of blue_block green_block)
    (on_top_of green_block yellow_block)
    (on_top_of orange_block purple_block)
    (on_top_of red_block blue_block)
    (on_top_of white_block red_block)
    (on_top_of yellow_block orange_block))))
