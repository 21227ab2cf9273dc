(define (problem kitchen-19)
  (:domain meta)
  (:objects
    brown_bowl - bowl
    sponge - cloth
    banana cutting_board mug water_cup - item
    rack - rack
    counter table - surface)
  (:init
    (clean table)
    (dirty counter)
    (flat sponge)
    (full water_cup)
    (hand_free)
    (in_bowl mug brown_bowl)
    (on_rack brown_bowl rack)
    (on_rack water_cup rack)
    (on_table banana)
    (on_table cutting_board)
    (on_table sponge))
  (:goal (and
    (clean counter)
    (full brown_bowl)
    (on_rack cutting_board rack))))
