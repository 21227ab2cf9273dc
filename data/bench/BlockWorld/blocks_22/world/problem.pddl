(define (problem blocks-22)
  (:domain skills)
  (:objects
    purple_block_1 purple_block_2 yellow_block_1 yellow_block_2 yellow_block_3 - block
    purple_bowl yellow_bowl - bowl
    table - table)
  (:init
    (clear purple_block_1)
    (clear yellow_block_3)
    (hand_free)
    (on_block purple_block_1 yellow_block_2)
    (on_block yellow_block_2 purple_block_2)
    (on_block yellow_block_3 yellow_block_1)
    (on_table purple_block_2 table)
    (on_table purple_bowl table)
    (on_table yellow_block_1 table)
    (on_table yellow_bowl table))
  (:goal (and
    (in_bowl purple_block_1 purple_bowl)
    (in_bowl purple_block_2 purple_bowl)
    (in_bowl yellow_block_1 yellow_bowl)
    (in_bowl yellow_block_2 yellow_bowl)
    (in_bowl yellow_block_3 yellow_bowl))))
