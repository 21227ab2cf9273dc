(define (problem blocks-11)
  (:domain meta)
  (:objects
    purple_block_1 purple_block_2 purple_block_3 yellow_block_1 yellow_block_2 yellow_block_3 - block
    purple_bowl yellow_bowl - bowl
    apple pen - item
    table - surface)
  (:init
    (clean table)
    (hand_free)
    (in_bowl pen yellow_bowl)
    (is_clear purple_block_2)
    (is_clear yellow_block_1)
    (is_clear yellow_block_2)
    (on_table apple)
    (on_table purple_block_1)
    (on_table purple_block_2)
    (on_table purple_block_3)
    (on_table purple_bowl)
    (on_table yellow_bowl)
    (on_top_of yellow_block_1 purple_block_1)
    (on_top_of yellow_block_2 yellow_block_3)
    (on_top_of yellow_block_3 purple_block_3))
  (:goal (and
    (in_bowl purple_block_1 purple_bowl)
    (in_bowl purple_block_2 purple_bowl)
    (in_bowl purple_block_3 purple_bowl)
    (in_bowl yellow_block_1 yellow_bowl)
    (in_bowl yellow_block_2 yellow_bowl)
    (in_bowl yellow_block_3 yellow_bowl))))
