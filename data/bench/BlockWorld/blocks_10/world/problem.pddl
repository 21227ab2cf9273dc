(define (problem blocks-10)
  (:domain skills)
  (:objects
    black_block blue_block orange_block pink_block - block
    apple - food
    table - table)
  (:init
    (clear pink_block)
    (hand_free)
    (on_block blue_block orange_block)
    (on_block orange_block black_block)
    (on_block pink_block blue_block)
    (on_table apple table)
    (on_table black_block table))
  (:goal (and
    (on_block blue_block black_block)
    (on_table black_block table)
    (on_table orange_block table)
    (on_table pink_block table))))
