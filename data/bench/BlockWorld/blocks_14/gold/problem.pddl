(define (problem blocks-14)
  (:domain meta)
  (:objects
    black_block brown_block green_block red_block - block
    red_drawer - drawer
    mug pen - item
    table - surface)
  (:init
    (clean table)
    (drawer_closed red_drawer)
    (hand_free)
    (inside green_block red_drawer)
    (is_clear black_block)
    (is_clear red_block)
    (on_table brown_block)
    (on_table mug)
    (on_table pen)
    (on_table red_block)
    (on_top_of black_block brown_block))
  (:goal (and
    (on_table green_block)
    (on_top_of black_block red_block)
    (on_top_of brown_block green_block)
    (on_top_of red_block brown_block))))
