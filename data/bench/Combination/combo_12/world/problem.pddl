(define (problem combo-12)
  (:domain skills)
  (:objects
    brown_block purple_block red_block - block
    red_drawer - drawer
    rack - rack
    table - table
    cutting_board stapler tape - tool)
  (:init
    (clear brown_block)
    (clear red_block)
    (drawer_closed red_drawer)
    (hand_free)
    (in_drawer tape red_drawer)
    (on_block brown_block purple_block)
    (on_rack cutting_board rack)
    (on_table purple_block table)
    (on_table red_block table)
    (on_table stapler table))
  (:goal (and
    (on_block brown_block purple_block)
    (on_block red_block brown_block)
    (on_table cutting_board table)
    (on_table purple_block table)
    (on_table tape table))))
