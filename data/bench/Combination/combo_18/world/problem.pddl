(define (problem combo-18)
  (:domain skills)
  (:objects
    pink_block red_block white_block - block
    green_bowl - bowl
    rag - cloth
    black_drawer - drawer
    corn tomato - food
    white_pot_lid - lid
    white_pot - pot
    rack - rack
    table - table
    fork - tool)
  (:init
    (clear pink_block)
    (clear white_block)
    (dirty table)
    (drawer_closed black_drawer)
    (flat rag)
    (hand_free)
    (in_drawer rag black_drawer)
    (in_pot fork white_pot)
    (in_pot tomato white_pot)
    (lid_on white_pot_lid white_pot)
    (on_block white_block red_block)
    (on_rack green_bowl rack)
    (on_table corn table)
    (on_table pink_block table)
    (on_table red_block table))
  (:goal (and
    (clean table)
    (drawer_closed black_drawer)
    (in_bowl tomato green_bowl)
    (in_drawer rag black_drawer)
    (in_pot corn white_pot)
    (lid_on white_pot_lid white_pot)
    (on_block pink_block red_block)
    (on_block red_block white_block)
    (on_table white_block table))))
