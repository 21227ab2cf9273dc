(define (problem blocks-17)
  (:domain skills)
  (:objects
    blue_block brown_block orange_block pink_block red_block white_block - block
    table - table)
  (:init
    (clear blue_block)
    (clear pink_block)
    (hand_free)
    (on_block brown_block red_block)
    (on_block orange_block white_block)
    (on_block pink_block brown_block)
    (on_block red_block orange_block)
    (on_table blue_block table)
    (on_table white_block table))
  (:goal (and
    (on_block brown_block white_block)
    (on_block pink_block brown_block)
    (on_block red_block blue_block)
    (on_table blue_block table)
    (on_table orange_block table)
    (on_table white_block table))))
