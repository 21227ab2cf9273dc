(define (problem blocks-24)
  (:domain skills)
  (:objects
    black_block blue_block green_block pink_block red_block white_block - block
    apple - food
    table - table)
  (:init
    (clear blue_block)
    (clear pink_block)
    (hand_free)
    (on_block blue_block red_block)
    (on_block green_block white_block)
    (on_block pink_block green_block)
    (on_block red_block black_block)
    (on_table apple table)
    (on_table black_block table)
    (on_table white_block table))
  (:goal (and
    (on_block blue_block red_block)
    (on_block green_block blue_block)
    (on_block white_block black_block)
    (on_table black_block table)
    (on_table pink_block table)
    (on_table red_block table))))
