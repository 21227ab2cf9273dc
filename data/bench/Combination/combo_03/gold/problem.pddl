(define (problem combo-03)
  (:domain meta)
  (:objects
    blue_block pink_block red_block - block
    orange_bowl red_bowl - bowl
    napkin - cloth
    corn mug - item
    purple_pot_lid - lid
    purple_pot - pot
    rack - rack
    table - surface)
  (:init
    (clean table)
    (flat napkin)
    (hand_free)
    (inside_pot corn purple_pot)
    (is_clear pink_block)
    (lid_on purple_pot_lid purple_pot)
    (on_rack orange_bowl rack)
    (on_rack red_bowl rack)
    (on_table mug)
    (on_table napkin)
    (on_table red_block)
    (on_top_of blue_block red_block)
    (on_top_of pink_block blue_block))
  (:goal (and
    (folded napkin)
    (in_bowl corn red_bowl)
    (in_bowl red_block orange_bowl))))
