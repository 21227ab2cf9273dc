(define (problem blocks-19)
  (:domain skills)
  (:objects
    black_block orange_block purple_block white_block yellow_block - block
    mug - cup
    table - table)
  (:init
    (clear orange_block)
    (clear yellow_block)
    (hand_free)
    (on_block orange_block black_block)
    (on_block white_block purple_block)
    (on_block yellow_block white_block)
    (on_table black_block table)
    (on_table mug table)
    (on_table purple_block table))
  (:goal (and
    (on_block orange_block black_block)
    (on_block yellow_block purple_block)
    (on_table black_block table)
    (on_table purple_block table)
    (on_table white_block table))))
