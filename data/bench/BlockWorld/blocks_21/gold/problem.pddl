(define (problem blocks-21)
  (:domain meta)
  (:objects
    blue_block brown_block green_block purple_block red_block - block
    pen - item
    table - surface)
  (:init
    (clean table)
    (hand_free)
    (is_clear brown_block)
    (on_table green_block)
    (on_table pen)
    (on_top_of blue_block green_block)
    (on_top_of brown_block purple_block)
    (on_top_of purple_block red_block)
    (on_top_of red_block blue_block))
  (:goal (and
    (on_table green_block)
    (on_table purple_block)
    (on_top_of blue_block green_block)
    (on_top_of brown_block red_block)
    (on_top_of red_block purple_block))))
