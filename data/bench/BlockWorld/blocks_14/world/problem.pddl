(define (problem blocks-14)
  (:domain skills)
  (:objects
    black_block brown_block green_block red_block - block
    mug - cup
    red_drawer - drawer
    table - table
    pen - tool)
  (:init
    (clear black_block)
    (clear red_block)
    (drawer_closed red_drawer)
    (hand_free)
    (in_drawer green_block red_drawer)
    (on_block black_block brown_block)
    (on_table brown_block table)
    (on_table mug table)
    (on_table pen table)
    (on_table red_block table))
  (:goal (and
    (on_block black_block red_block)
    (on_block brown_block green_block)
    (on_block red_block brown_block)
    (on_table green_block table))))
