(define (problem combo-01)
  (:domain meta)
  (:objects
    green_block purple_block white_block - block
    green_bowl - bowl
    shirt - cloth
    apple juice_cup knife - item
    rack - rack
    table - surface)
  (:init
    (clean table)
    (flat shirt)
    (full juice_cup)
    (hand_free)
    (is_clear green_block)
    (is_clear purple_block)
    (is_clear white_block)
    (on_rack knife rack)
    (on_table apple)
    (on_table green_block)
    (on_table juice_cup)
    (on_table purple_block)
    (on_table shirt)
    (on_table white_block))
  (:goal (and
    (full green_bowl)
    (on_table green_block)
    (on_table purple_block)
    (on_top_of white_block green_block)
    (scrunched shirt))))
