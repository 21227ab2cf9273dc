(define (problem combo-16)
  (:domain meta)
  (:objects
    brown_block orange_block yellow_block - block
    pink_bowl white_bowl - bowl
    sponge - cloth
    ladle onion - item
    yellow_pot_lid - lid
    yellow_pot - pot
    rack - rack
    table - surface)
  (:init
    (dirty table)
    (flat sponge)
    (hand_free)
    (inside_pot onion yellow_pot)
    (is_clear yellow_block)
    (lid_on yellow_pot_lid yellow_pot)
    (on_rack pink_bowl rack)
    (on_rack white_bowl rack)
    (on_table brown_block)
    (on_table ladle)
    (on_table sponge)
    (on_top_of orange_block brown_block)
    (on_top_of yellow_block orange_block))
  (:goal (and
    (clean table)
    (in_bowl brown_block white_bowl)
    (in_bowl onion pink_bowl))))
