(define (problem combo-01)
  (:domain skills)
  (:objects
    green_block purple_block white_block - block
    green_bowl - bowl
    shirt - cloth
    juice_cup - cup
    apple - food
    rack - rack
    table - table
    knife - tool)
  (:init
    (clear green_block)
    (clear purple_block)
    (clear white_block)
    (flat shirt)
    (full juice_cup)
    (hand_free)
    (on_rack knife rack)
    (on_table apple table)
    (on_table green_block table)
    (on_table juice_cup table)
    (on_table purple_block table)
    (on_table shirt table)
    (on_table white_block table))
  (:goal (and
    (filled green_bowl)
    (on_block white_block green_block)
    (on_table green_block table)
    (on_table purple_block table)
    (scrunched shirt))))
