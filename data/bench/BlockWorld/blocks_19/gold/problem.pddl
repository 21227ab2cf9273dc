(define (problem blocks-19)
  (:domain meta)
  (:objects
    black_block orange_block purple_block white_block yellow_block - block
    mug - item
    table - surface)
  (:init
    (clean table)
    (hand_free)
    (is_clear orange_block)
    (is_clear yellow_block)
    (on_table black_block)
    (on_table mug)
    (on_table purple_block)
    (on_top_of orange_block black_block)
    (on_top_of white_block purple_block)
    (on_top_of yellow_block white_block))
  (:goal (and
    (on_table black_block)
    (on_table purple_block)
    (on_table white_block)
    (on_top_of orange_block black_block)
    (on_top_of yellow_block purple_block))))
