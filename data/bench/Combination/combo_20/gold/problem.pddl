(define (problem combo-20)
  (:domain meta)
  (:objects
    orange_block pink_block red_block - block
    black_bowl - bowl
    towel - cloth
    egg ladle scissors - item
    white_pot_lid - lid
    white_pot - pot
    rack - rack
    table - surface)
  (:init
    (dirty table)
    (flat towel)
    (hand_free)
    (inside_pot egg white_pot)
    (is_clear orange_block)
    (lid_on white_pot_lid white_pot)
    (on_rack black_bowl rack)
    (on_rack ladle rack)
    (on_table red_block)
    (on_table scissors)
    (on_table towel)
    (on_top_of orange_block pink_block)
    (on_top_of pink_block red_block))
  (:goal (and
    (clean table)
    (in_bowl egg black_bowl)
    (in_bowl red_block black_bowl))))
