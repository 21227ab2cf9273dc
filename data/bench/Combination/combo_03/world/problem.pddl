(define (problem combo-03)
  (:domain skills)
  (:objects
    blue_block pink_block red_block - block
    orange_bowl red_bowl - bowl
    napkin - cloth
    mug - cup
    corn - food
    purple_pot_lid - lid
    purple_pot - pot
    rack - rack
    table - table)
  (:init
    (clear pink_block)
    (flat napkin)
    (hand_free)
    (in_pot corn purple_pot)
    (lid_on purple_pot_lid purple_pot)
    (on_block blue_block red_block)
    (on_block pink_block blue_block)
    (on_rack orange_bowl rack)
    (on_rack red_bowl rack)
    (on_table mug table)
    (on_table napkin table)
    (on_table red_block table))
  (:goal (and
    (folded napkin)
    (in_bowl corn red_bowl)
    (in_bowl red_block orange_bowl))))
