(define (problem kitchen-13)
  (:domain meta)
  (:objects
    yellow_bowl - bowl
    sponge - cloth
    white_drawer - drawer
    cutting_board knife spoon - item
    rack - rack
    counter table - surface)
  (:init
    (clean table)
    (dirty counter)
    (drawer_closed white_drawer)
    (flat sponge)
    (hand_free)
    (inside sponge white_drawer)
    (on_rack cutting_board rack)
    (on_rack knife rack)
    (on_rack yellow_bowl rack)
    (on_table spoon))
  (:goal (and
    (clean counter)
    (on_table cutting_board)
    (stirred yellow_bowl))))
