(define (problem blocks-25)
  (:domain skills)
  (:objects
    blue_block green_block orange_block purple_block red_block white_block yellow_block - block
    mug - cup
    wooden_drawer - drawer
    table - table)
  (:init
    (clear purple_block)
    (drawer_closed wooden_drawer)
    (hand_free)
    (in_drawer white_block wooden_drawer)
    (on_block blue_block red_block)
    (on_block green_block blue_block)
    (on_block orange_block yellow_block)
    (on_block purple_block orange_block)
    (on_block yellow_block green_block)
    (on_table mug table)
    (on_table red_block table))
  (:goal (and
    (drawer_closed wooden_drawer)
    (on_block blue_block green_block)
    (on_block green_block yellow_block)
    (on_block orange_block purple_block)
    (on_block red_block blue_block)
    (on_block white_block red_block)
    (on_block yellow_block orange_block)
    (on_table purple_block table))))
