(define (problem blocks-13)
  (:domain meta)
  (:objects
    black_block blue_block brown_block green_block purple_block red_block yellow_block - block
    mug - item
    table - surface)
  (:init
    (clean table)
    (hand_free)
    (is_clear red_block)
    (on_table green_block)
    (on_table mug)
    (on_top_of black_block yellow_block)
    (on_top_of blue_block green_block)
    (on_top_of brown_block purple_block)
    (on_top_of purple_block black_block)
    (on_top_of red_block brown_block)
    (on_top_of yellow_block blue_block))
  (:goal (and
    (on_table green_block)
    (on_top_of black_block red_block)
    (on_top_of blue_block green_block)
    (on_top_of brown_block blue_block)
    (on_top_of purple_block brown_block)
    (on_top_of red_block purple_block)
    (on_top_of yellow_block black_block))))
