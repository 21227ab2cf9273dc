(define (problem blocks-15)
  (:domain meta)
  (:objects
    blue_block purple_block red_block white_block - block
    blue_drawer - drawer
    table - surface)
  (:init
    (clean table)
    (drawer_closed blue_drawer)
    (hand_free)
    (inside purple_block blue_drawer)
    (inside white_block blue_drawer)
    (is_clear blue_block)
    (is_clear red_block)
    (on_table blue_block)
    (on_table red_block))
  (:goal (and
    (on_table purple_block)
    (on_top_of blue_block purple_block)
    (on_top_of red_block white_block)
    (on_top_of white_block blue_block))))
