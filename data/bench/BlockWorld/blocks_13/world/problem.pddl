(define (problem blocks-13)
  (:domain skills)
  (:objects
    black_block blue_block brown_block green_block purple_block red_block yellow_block - block
    mug - cup
    table - table)
  (:init
    (clear red_block)
    (hand_free)
    (on_block black_block yellow_block)
    (on_block blue_block green_block)
    (on_block brown_block purple_block)
    (on_block purple_block black_block)
    (on_block red_block brown_block)
    (on_block yellow_block blue_block)
    (on_table green_block table)
    (on_table mug table))
  (:goal (and
    (on_block black_block red_block)
    (on_block blue_block green_block)
    (on_block brown_block blue_block)
    (on_block purple_block brown_block)
    (on_block red_block purple_block)
    (on_block yellow_block black_block)
    (on_table green_block table))))
