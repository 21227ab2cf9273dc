(define (problem blocks-23)
  (:domain meta)
  (:objects
    black_block brown_block orange_block purple_block red_block yellow_block - block
    red_drawer - drawer
    table - surface)
  (:init
    (clean table)
    (drawer_closed red_drawer)
    (hand_free)
    (inside brown_block red_drawer)
    (is_clear orange_block)
    (on_table yellow_block)
    (on_top_of black_block red_block)
    (on_top_of orange_block black_block)
    (on_top_of purple_block yellow_block)
    (on_top_of red_block purple_block))
  (:goal (and
    (on_table purple_block)
    (on_top_of black_block purple_block)
    (on_top_of brown_block red_block)
    (on_top_of orange_block yellow_block)
    (on_top_of red_block black_block)
    (on_top_of yellow_block brown_block))))
