(define (problem blocks-04)
  (:domain meta)
  (:objects
    blue_block green_block orange_block purple_block red_block white_block yellow_block - block
    mug - item
    table - surface)
  (:init
    (clean table)
    (hand_free)
    (is_clear orange_block)
    (is_clear red_block)
    (is_clear white_block)
    (on_table blue_block)
    (on_table mug)
    (on_table purple_block)
    (on_table white_block)
    (on_top_of green_block yellow_block)
    (on_top_of orange_block green_block)
    (on_top_of red_block purple_block)
    (on_top_of yellow_block blue_block))
  (:goal (and
    (on_table red_block)
    (on_table white_block)
    (on_table yellow_block)
    (on_top_of blue_block green_block)
    (on_top_of green_block white_block)
    (on_top_of orange_block yellow_block)
    (on_top_of purple_block orange_block))))
