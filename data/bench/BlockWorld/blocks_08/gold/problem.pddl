(define (problem blocks-08)
  (:domain meta)
  (:objects
    blue_block green_block orange_block red_block white_block yellow_block - block
    blue_drawer - drawer
    apple mug - item
    table - surface)
  (:init
    (clean table)
    (drawer_closed blue_drawer)
    (hand_free)
    (inside blue_block blue_drawer)
    (inside white_block blue_drawer)
    (is_clear green_block)
    (is_clear red_block)
    (on_table apple)
    (on_table mug)
    (on_table red_block)
    (on_table yellow_block)
    (on_top_of green_block orange_block)
    (on_top_of orange_block yellow_block))
  (:goal (and
    (drawer_closed blue_drawer)
    (on_table blue_block)
    (on_top_of green_block orange_block)
    (on_top_of orange_block blue_block)
    (on_top_of red_block yellow_block)
    (on_top_of white_block green_block)
    (on_top_of yellow_block white_block))))
