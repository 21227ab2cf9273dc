(define (problem blocks-05)
  (:domain skills)
  (:objects
    green_block_1 green_block_2 yellow_block_1 yellow_block_2 - block
    green_bowl yellow_bowl - bowl
    apple - food
    table - table)
  (:init
    (clear green_block_1)
    (clear yellow_block_1)
    (clear yellow_block_2)
    (hand_free)
    (in_bowl apple green_bowl)
    (on_block yellow_block_2 green_block_2)
    (on_table green_block_1 table)
    (on_table green_block_2 table)
    (on_table green_bowl table)
    (on_table yellow_block_1 table)
    (on_table yellow_bowl table))
  (:goal (and
    (in_bowl green_block_1 green_bowl)
    (in_bowl green_block_2 green_bowl)
    (in_bowl yellow_block_1 yellow_bowl)
    (in_bowl yellow_block_2 yellow_bowl))))
