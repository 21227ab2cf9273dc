(define (problem blocks-16)
  (:domain meta)
  (:objects
    green_block_1 green_block_2 yellow_block_1 yellow_block_2 - block
    green_bowl yellow_bowl - bowl
    table - surface)
  (:init
    (clean table)
    (hand_free)
    (is_clear green_block_1)
    (is_clear yellow_block_1)
    (is_clear yellow_block_2)
    (on_table green_block_1)
    (on_table green_block_2)
    (on_table green_bowl)
    (on_table yellow_block_2)
    (on_table yellow_bowl)
    (on_top_of yellow_block_1 green_block_2))
  (:goal (and
    (in_bowl green_block_1 green_bowl)
    (in_bowl green_block_2 green_bowl)
    (in_bowl yellow_block_1 yellow_bowl)
    (in_bowl yellow_block_2 yellow_bowl))))
