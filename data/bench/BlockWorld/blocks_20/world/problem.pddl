(define (problem blocks-20)
  (:domain skills)
  (:objects
    green_block orange_block purple_block red_block white_block - block
    mug - cup
    pink_drawer - drawer
    table - table)
  (:init
    (clear green_block)
    (clear red_block)
    (drawer_closed pink_drawer)
    (hand_free)
    (in_drawer mug pink_drawer)
    (in_drawer orange_block pink_drawer)
    (in_drawer white_block pink_drawer)
    (on_block red_block purple_block)
    (on_table green_block table)
    (on_table purple_block table))
  (:goal (and
    (on_block green_block purple_block)
    (on_block orange_block green_block)
    (on_block purple_block white_block)
    (on_block white_block red_block)
    (on_table red_block table))))
