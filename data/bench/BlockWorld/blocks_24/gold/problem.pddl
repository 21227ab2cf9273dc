(define (problem blocks-24)
  (:domain meta)
  (:objects
    black_block blue_block green_block pink_block red_block white_block - block
    apple - item
    table - surface)
  (:init
    (clean table)
    (hand_free)
    (is_clear blue_block)
    (is_clear pink_block)
    (on_table apple)
    (on_table black_block)
    (on_table white_block)
    (on_top_of blue_block red_block)
    (on_top_of green_block white_block)
    (on_top_of pink_block green_block)
    (on_top_of red_block black_block))
  (:goal (and
    (on_table black_block)
    (on_table pink_block)
    (on_table red_block)
    (on_top_of blue_block red_block)
    (on_top_of green_block blue_block)
    (on_top_of white_block black_block))))
