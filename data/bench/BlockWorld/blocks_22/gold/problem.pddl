(define (problem blocks-22)
  (:domain meta)
  (:objects
    purple_block_1 purple_block_2 yellow_block_1 yellow_block_2 yellow_block_3 - block
    purple_bowl yellow_bowl - bowl
    table - surface)
  (:init
    (clean table)
    (hand_free)
    (is_clear purple_block_1)
    (is_clear yellow_block_3)
    (on_table purple_block_2)
    (on_table purple_bowl)
    (on_table yellow_block_1)
    (on_table yellow_bowl)
    (on_top_of purple_block_1 yellow_block_2)
    (on_top_of yellow_block_2 purple_block_2)
    (on_top_of yellow_block_3 yellow_block_1))
  (:goal (and
    (in_bowl purple_block_1 purple_bowl)
    (in_bowl purple_block_2 purple_bowl)
    (in_bowl yellow_block_1 yellow_bowl)
    (in_bowl yellow_block_2 yellow_bowl)
    (in_bowl yellow_block_3 yellow_bowl))))
