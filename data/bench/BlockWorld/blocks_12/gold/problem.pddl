(define (problem blocks-12)
  (:domain meta)
  (:objects
    black_block brown_block green_block orange_block purple_block red_block - block
    black_drawer - drawer
    table - surface)
  (:init
    (clean table)
    (drawer_closed black_drawer)
    (hand_free)
    (inside black_block black_drawer)
    (is_clear green_block)
    (is_clear orange_block)
    (on_table brown_block)
    (on_table purple_block)
    (on_top_of green_block red_block)
    (on_top_of orange_block brown_block)
    (on_top_of red_block purple_block))
  (:goal (and
    (on_table orange_block)
    (on_top_of black_block purple_block)
    (on_top_of brown_block green_block)
    (on_top_of green_block black_block)
    (on_top_of purple_block red_block)
    (on_top_of red_block orange_block))))
