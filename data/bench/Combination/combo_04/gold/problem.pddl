(define (problem combo-04)
  (:domain meta)
  (:objects
    black_block orange_block purple_block - block
    pink_bowl - bowl
    rag - cloth
    red_drawer - drawer
    banana stapler tomato - item
    red_pot_lid - lid
    red_pot - pot
    rack - rack
    table - surface)
  (:init
    (dirty table)
    (drawer_closed red_drawer)
    (flat rag)
    (hand_free)
    (inside banana red_drawer)
    (inside rag red_drawer)
    (inside stapler red_drawer)
    (inside_pot tomato red_pot)
    (is_clear black_block)
    (lid_on red_pot_lid red_pot)
    (on_rack pink_bowl rack)
    (on_table purple_block)
    (on_top_of black_block orange_block)
    (on_top_of orange_block purple_block))
  (:goal (and
    (clean table)
    (in_bowl purple_block pink_bowl)
    (in_bowl tomato pink_bowl))))
