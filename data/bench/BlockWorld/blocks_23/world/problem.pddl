(define (problem blocks-23)
  (:domain skills)
  (:objects
    black_block brown_block orange_block purple_block red_block yellow_block - block
    red_drawer - drawer
    table - table)
  (:init
    (clear orange_block)
    (drawer_closed red_drawer)
    (hand_free)
    (in_drawer brown_block red_drawer)
    (on_block black_block red_block)
    (on_block orange_block black_block)
    (on_block purple_block yellow_block)
    (on_block red_block purple_block)
    (on_table yellow_block table))
  (:goal (and
    (on_block black_block purple_block)
    (on_block brown_block red_block)
    (on_block orange_block yellow_block)
    (on_block red_block black_block)
    (on_block yellow_block brown_block)
    (on_table purple_block table))))
