(define (problem blocks-12)
  (:domain skills)
  (:objects
    black_block brown_block green_block orange_block purple_block red_block - block
    black_drawer - drawer
    table - table)
  (:init
    (clear green_block)
    (clear orange_block)
    (drawer_closed black_drawer)
    (hand_free)
    (in_drawer black_block black_drawer)
    (on_block green_block red_block)
    (on_block orange_block brown_block)
    (on_block red_block purple_block)
    (on_table brown_block table)
    (on_table purple_block table))
  (:goal (and
    (on_block black_block purple_block)
    (on_block brown_block green_block)
    (on_block green_block black_block)
    (on_block purple_block red_block)
    (on_block red_block orange_block)
    (on_table orange_block table))))
