(define (problem blocks-18)
  (:domain meta)
  (:objects
    brown_block green_block pink_block red_block - block
    purple_drawer - drawer
    mug - item
    table - surface)
  (:init
    (clean table)
    (drawer_closed purple_drawer)
    (hand_free)
    (inside pink_block purple_drawer)
    (is_clear green_block)
    (on_table mug)
    (on_table red_block)
    (on_top_of brown_block red_block)
    (on_top_of green_block brown_block))
  (:goal (and
    (on_table brown_block)
    (on_top_of green_block pink_block)
    (on_top_of pink_block brown_block)
    (on_top_of red_block green_block))))
