(define (problem blocks-10)
  (:domain meta)
  (:objects
    black_block blue_block orange_block pink_block - block
    apple - item
    table - surface)
  (:init
    (clean table)
    (hand_free)
    (is_clear pink_block)
    (on_table apple)
    (on_table black_block)
    (on_top_of blue_block orange_block)
    (on_top_of orange_block black_block)
    (on_top_of pink_block blue_block))
  (:goal (and
    (on_table black_block)
    (on_table orange_block)
    (on_table pink_block)
    (on_top_of blue_block black_block))))
