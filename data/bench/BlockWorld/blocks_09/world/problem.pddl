(define (problem blocks-09)
  (:domain skills)
  (:objects
    red_block_1 red_block_2 red_block_3 yellow_block_1 yellow_block_2 yellow_block_3 - block
    red_bowl yellow_bowl - bowl
    apple - food
    table - table)
  (:init
    (clear red_block_2)
    (clear yellow_block_2)
    (hand_free)
    (on_block red_block_2 red_block_3)
    (on_block red_block_3 yellow_block_1)
    (on_block yellow_block_2 yellow_block_3)
    (on_block yellow_block_3 red_block_1)
    (on_table apple table)
    (on_table red_block_1 table)
    (on_table red_bowl table)
    (on_table yellow_block_1 table)
    (on_table yellow_bowl table))
  (:goal (and
    (in_bowl red_block_1 red_bowl)
    (in_bowl red_block_2 red_bowl)
    (in_bowl red_block_3 red_bowl)
    (in_bowl yellow_block_1 yellow_bowl)
    (in_bowl yellow_block_2 yellow_bowl)
    (in_bowl yellow_block_3 yellow_bowl))))
