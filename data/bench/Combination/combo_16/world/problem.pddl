(define (problem combo-16)
  (:domain skills)
  (:objects
    brown_block orange_block yellow_block - block
    pink_bowl white_bowl - bowl
    sponge - cloth
    onion - food
    yellow_pot_lid - lid
    yellow_pot - pot
    rack - rack
    table - table
    ladle - tool)
  (:init
    (clear yellow_block)
    (dirty table)
    (flat sponge)
    (hand_free)
    (in_pot onion yellow_pot)
    (lid_on yellow_pot_lid yellow_pot)
    (on_block orange_block brown_block)
    (on_block yellow_block orange_block)
    (on_rack pink_bowl rack)
    (on_rack white_bowl rack)
    (on_table brown_block table)
    (on_table ladle table)
    (on_table sponge table))
  (:goal (and
    (clean table)
    (in_bowl brown_block white_bowl)
    (in_bowl onion pink_bowl))))
