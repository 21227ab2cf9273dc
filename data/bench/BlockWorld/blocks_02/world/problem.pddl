(define (problem blocks-02)
  (:domain skills)
  (:objects
    orange_block_1 orange_block_2 red_block_1 red_block_2 red_block_3 - block
    orange_bowl red_bowl - bowl
    mug - cup
    apple - food
    table - table)
  (:init
    (clear orange_block_1)
    (clear orange_block_2)
    (clear red_block_1)
    (hand_free)
    (on_block orange_block_1 red_block_3)
    (on_block red_block_1 red_block_2)
    (on_table apple table)
    (on_table mug table)
    (on_table orange_block_2 table)
    (on_table orange_bowl table)
    (on_table red_block_2 table)
    (on_table red_block_3 table)
    (on_table red_bowl table))
  (:goal (and
    (in_bowl orange_block_1 orange_bowl)
    (in_bowl orange_block_2 orange_bowl)
    (in_bowl red_block_1 red_bowl)
    (in_bowl red_block_2 red_bowl)
    (in_bowl red_block_3 red_bowl))))
