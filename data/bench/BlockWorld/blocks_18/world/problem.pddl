(define (problem blocks-18)
  (:domain skills)
  (:objects
    brown_block green_block pink_block red_block - block
    mug - cup
    purple_drawer - drawer
    table - table)
  (:init
    (clear green_block)
    (drawer_closed purple_drawer)
    (hand_free)
    (in_drawer pink_block purple_drawer)
    (on_block brown_block red_block)
    (on_block green_block brown_block)
    (on_table mug table)
    (on_table red_block table))
  (:goal (and
    (on_block green_block pink_block)
    (on_block pink_block brown_block)
    (on_block red_block green_block)
    (on_table brown_block table))))
