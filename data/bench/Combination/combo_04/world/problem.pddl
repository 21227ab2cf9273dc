(define (problem combo-04)
  (:domain skills)
  (:objects
    black_block orange_block purple_block - block
    pink_bowl - bowl
    rag - cloth
    red_drawer - drawer
    banana tomato - food
    red_pot_lid - lid
    red_pot - pot
    rack - rack
    table - table
    stapler - tool)
  (:init
    (clear black_block)
    (dirty table)
    (drawer_closed red_drawer)
    (flat rag)
    (hand_free)
    (in_drawer banana red_drawer)
    (in_drawer rag red_drawer)
    (in_drawer stapler red_drawer)
    (in_pot tomato red_pot)
    (lid_on red_pot_lid red_pot)
    (on_block black_block orange_block)
    (on_block orange_block purple_block)
    (on_rack pink_bowl rack)
    (on_table purple_block table))
  (:goal (and
    (clean table)
    (in_bowl purple_block pink_bowl)
    (in_bowl tomato pink_bowl))))
