(define (problem blocks-04)
  (:domain skills)
  (:objects
    blue_block green_block orange_block purple_block red_block white_block yellow_block - block
    mug - cup
    table - table)
  (:init
    (clear orange_block)
    (clear red_block)
    (clear white_block)
    (hand_free)
    (on_block green_block yellow_block)
    (on_block orange_block green_block)
    (on_block red_block purple_block)
    (on_block yellow_block blue_block)
    (on_table blue_block table)
    (on_table mug table)
    (on_table purple_block table)
    (on_table white_block table))
  (:goal (and
    (on_block blue_block green_block)
    (on_block green_block white_block)
    (on_block orange_block yellow_block)
    (on_block purple_block orange_block)
    (on_table red_block table)
    (on_table white_block table)
    (on_table yellow_block table))))
