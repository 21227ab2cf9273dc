(define (problem blocks-06)
  (:domain meta)
  (:objects
    green_block_1 green_block_2 red_block_1 red_block_2 red_block_3 - block
    green_bowl red_bowl - bowl
    apple - item
    table - surface)
  (:init
    (clean table)
    (hand_free)
    (is_clear green_block_1)
    (is_clear red_block_1)
    (is_clear red_block_2)
    (on_table apple)
    (on_table green_block_2)
    (on_table green_bowl)
    (on_table red_block_1)
    (on_table red_block_2)
    (on_table red_bowl)
    (on_top_of green_block_1 red_block_3)
    (on_top_of red_block_3 green_block_2))
  (:goal (and
    (in_bowl green_block_1 green_bowl)
    (in_bowl green_block_2 green_bowl)
    (in_bowl red_block_1 red_bowl)
    (in_bowl red_block_2 red_bowl)
    (in_bowl red_block_3 red_bowl))))
