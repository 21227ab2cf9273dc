(define (problem blocks-02)
  (:domain meta)
  (:objects
    orange_block_1 orange_block_2 red_block_1 red_block_2 red_block_3 - block
    orange_bowl red_bowl - bowl
    apple mug - item
    table - surface)
  (:init
    (clean table)
    (hand_free)
    (is_clear orange_block_1)
    (is_clear orange_block_2)
    (is_clear red_block_1)
    (on_table apple)
    (on_table mug)
    (on_table orange_block_2)
    (on_table orange_bowl)
    (on_table red_block_2)
    (on_table red_block_3)
    (on_table red_bowl)
    (on_top_of orange_block_1 red_block_3)
    (on_top_of red_block_1 red_block_2))
  (:goal (and
    (in_bowl orange_block_1 orange_bowl)
    (in_bowl orange_block_2 orange_bowl)
    (in_bowl red_block_1 red_bowl)
    (in_bowl red_block_2 red_bowl)
    (in_bowl red_block_3 red_bowl))))
