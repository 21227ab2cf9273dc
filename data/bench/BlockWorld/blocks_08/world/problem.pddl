(define (problem blocks-08)
  (:domain skills)
  (:objects
    blue_block green_block orange_block red_block white_block yellow_block - block
    mug - cup
    blue_drawer - drawer
    apple - food
    table - table)
  (:init
    (clear green_block)
    (clear red_block)
    (drawer_closed blue_drawer)
    (hand_free)
    (in_drawer blue_block blue_drawer)
    (in_drawer white_block blue_drawer)
    (on_block green_block orange_block)
    (on_block orange_block yellow_block)
    (on_table apple table)
    (on_table mug table)
    (on_table red_block table)
    (on_table yellow_block table))
  (:goal (and
    (drawer_closed blue_drawer)
    (on_block green_block orange_block)
    (on_block orange_block blue_block)
    (on_block red_block yellow_block)
    (on_block white_block green_block)
    (on_block yellow_block white_block)
    (on_table blue_block table))))
