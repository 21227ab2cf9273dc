(define (problem blocks-17)
  (:domain meta)
  (:objects
    blue_block brown_block orange_block pink_block red_block white_block - block
    table - surface)
  (:init
    (clean table)
    (hand_free)
    (is_clear blue_block)
    (is_clear pink_block)
    (on_table blue_block)
    (on_table white_block)
    (on_top_of brown_block red_block)
    (on_top_of orange_block white_block)
    (on_top_of pink_block brown_block)
    (on_top_of red_block orange_block))
  (:goal (and
    (on_table blue_block)
    (on_table orange_block)
    (on_table white_block)
    (on_top_of brown_block white_block)
    (on_top_of pink_block brown_block)
    (on_top_of red_block blue_block))))
