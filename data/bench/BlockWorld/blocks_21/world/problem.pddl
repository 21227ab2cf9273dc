(define (problem blocks-21)
  (:domain skills)
  (:objects
    blue_block brown_block green_block purple_block red_block - block
    table - table
    pen - tool)
  (:init
    (clear brown_block)
    (hand_free)
    (on_block blue_block green_block)
    (on_block brown_block purple_block)
    (on_block purple_block red_block)
    (on_block red_block blue_block)
    (on_table green_block table)
    (on_table pen table))
  (:goal (and
    (on_block blue_block green_block)
    (on_block brown_block red_block)
    (on_block red_block purple_block)
    (on_table green_block table)
    (on_table purple_block table))))
