(define (problem blocks-09)
  (:domain meta)
  (:objects
    red_block_1 red_block_2 red_block_3 yellow_block_1 yellow_block_2 yellow_block_3 - block
    red_bowl yellow_bowl - bowl
    apple - item
    table - surface)
  (:init
    (clean table)
    (hand_free)
    (is_clear red_block_2)
    (is_clear yellow_block_2)
    (on_table apple)
    (on_table red_block_1)
    (on_table red_bowl)
    (on_table yellow_block_1)
    (on_table yellow_bowl)
    (on_top_of red_block_2 red_block_3)
    (on_top_of red_block_3 yellow_block_1)
    (on_top_of yellow_block_2 yellow_block_3)
    (on_top_of yellow_block_3 red_block_1))
  (:goal (and
    (in_bowl red_block_1 red_bowl)
    (in_bowl red_block_2 red_bowl)
    (in_bowl red_block_3 red_bowl)
    (in_bowl yellow_block_1 yellow_bowl)
    (in_bowl yellow_block_2 yellow_bowl)
    (in_bowl yellow_block_3 yellow_bowl))))
