(define (problem blocks-06)
  (:domain skills)
  (:objects
    green_block_1 green_block_2 red_block_1 red_block_2 red_block_3 - block
    green_bowl red_bowl - bowl
    apple - food
    table - table)
  (:init
    (clear green_block_1)
    (clear red_block_1)
    (clear red_block_2)
    (hand_free)
    (on_block green_block_1 red_block_3)
    (on_block red_block_3 green_block_2)
    (on_table apple table)
    (on_table green_block_2 table)
    (on_table green_bowl table)
    (on_table red_block_1 table)
    (on_table red_block_2 table)
    (on_table red_bowl table))
  (:goal (and
    (in_bowl green_block_1 green_bowl)
    (in_bowl green_block_2 green_bowl)
    (in_bowl red_block_1 red_bowl)
    (in_bowl red_block_2 red_bowl)
    (in_bowl red_block_3 red_bowl))))
