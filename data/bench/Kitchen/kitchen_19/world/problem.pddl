(define (problem kitchen-19)
  (:domain skills)
  (:objects
    brown_bowl - bowl
    sponge - cloth
    mug water_cup - cup
    banana - food
    rack - rack
    counter - surface
    table - table
    cutting_board - tool)
  (:init
    (dirty counter)
    (flat sponge)
    (full water_cup)
    (hand_free)
    (in_bowl mug brown_bowl)
    (on_rack brown_bowl rack)
    (on_rack water_cup rack)
    (on_table banana table)
    (on_table cutting_board table)
    (on_table sponge table))
  (:goal (and
    (clean counter)
    (filled brown_bowl)
    (on_rack cutting_board rack))))
