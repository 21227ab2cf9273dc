(define (problem combo-18)
  (:domain meta)
  (:objects
    pink_block red_block white_block - block
    green_bowl - bowl
    rag - cloth
    black_drawer - drawer
    corn fork tomato - item
    white_pot_lid - lid
    white_pot - pot
    rack - rack
    table - surface)
  (:init
    (dirty table)
    (drawer_closed black_drawer)
    (flat rag)
    (hand_free)
    (inside rag black_drawer)
    (inside_pot fork white_pot)
    (inside_pot tomato white_pot)
    (is_clear pink_block)
    (is_clear white_block)
    (lid_on white_pot_lid white_pot)
    (on_rack green_bowl rack)
    (on_table corn)
    (on_table pink_block)
    (on_table red_block)
    (on_top_of white_block red_block))
  (:goal (and
    (clean table)
    (drawer_closed black_drawer)
    (in_bowl tomato green_bowl)
    (inside rag black_drawer)
    (inside_pot corn white_pot)
    (lid_on white_pot_lid white_pot)
    (on_table white_block)
    (on_top_of pink_block red_block)
    (on_top_of red_block white_block))))
