(define (problem kitchen-03)
  (:domain meta)
  (:objects
    brown_bowl orange_bowl - bowl
    sponge tea_towel - cloth
    green_drawer - drawer
    apple milk_cup spatula - item
    rack - rack
    counter table - surface)
  (:init
    (clean table)
    (dirty counter)
    (drawer_closed green_drawer)
    (flat sponge)
    (flat tea_towel)
    (full milk_cup)
    (hand_free)
    (inside sponge green_drawer)
    (on_rack brown_bowl rack)
    (on_rack orange_bowl rack)
    (on_table apple)
    (on_table milk_cup)
    (on_table spatula)
    (on_table tea_towel))
  (:goal (and
    (clean counter)
    (drawer_closed green_drawer)
    (folded tea_towel)
    (full orange_bowl)
    (inside sponge green_drawer)
    (stirred brown_bowl))))
