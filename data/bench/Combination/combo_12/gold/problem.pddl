(define (problem combo-12)
  (:domain meta)
  (:objects
    brown_block purple_block red_block - block
    red_drawer - drawer
    cutting_board stapler tape - item
    rack - rack
    table - surface)
  (:init
    (clean table)
    (drawer_closed red_drawer)
    (hand_free)
    (inside tape red_drawer)
    (is_clear brown_block)
    (is_clear red_block)
    (on_rack cutting_board rack)
    (on_table purple_block)
    (on_table red_block)
    (on_table stapler)
    (on_top_of brown_block purple_block))
  (:goal (and
    (on_table cutting_board)
    (on_table purple_block)
    (on_table tape)
    (on_top_of brown_block purple_block)
    (on_top_of red_block brown_block))))
