(define (problem combo-20)
  (:domain skills)
  (:objects
    orange_block pink_block red_block - block
    black_bowl - bowl
    towel - cloth
    egg - food
    white_pot_lid - lid
    white_pot - pot
    rack - rack
    table - table
    ladle scissors - tool)
  (:init
    (clear orange_block)
    (dirty table)
    (flat towel)
    (hand_free)
    (in_pot egg white_pot)
    (lid_on white_pot_lid white_pot)
    (on_block orange_block pink_block)
    (on_block pink_block red_block)
    (on_rack black_bowl rack)
    (on_rack ladle rack)
    (on_table red_block table)
    (on_table scissors table)
    (on_table towel table))
  (:goal (and
    (clean table)
    (in_bowl egg black_bowl)
    (in_bowl red_block black_bowl))))
