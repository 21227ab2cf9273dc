(define (problem blocks-15)
  (:domain skills)
  (:objects
    blue_block purple_block red_block white_block - block
    blue_drawer - drawer
    table - table)
  (:init
    (clear blue_block)
    (clear red_block)
    (drawer_closed blue_drawer)
    (hand_free)
    (in_drawer purple_block blue_drawer)
    (in_drawer white_block blue_drawer)
    (on_table blue_block table)
    (on_table red_block table))
  (:goal (and
    (on_block blue_block purple_block)
    (on_block red_block white_block)
    (on_block white_block blue_block)
    (on_table purple_block table))))
