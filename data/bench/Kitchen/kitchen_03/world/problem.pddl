(define (problem kitchen-03)
  (:domain skills)
  (:objects
    brown_bowl orange_bowl - bowl
    sponge tea_towel - cloth
    milk_cup - cup
    green_drawer - drawer
    apple - food
    rack - rack
    counter - surface
    table - table
    spatula - utensil)
  (:init
    (dirty counter)
    (drawer_closed green_drawer)
    (flat sponge)
    (flat tea_towel)
    (full milk_cup)
    (hand_free)
    (in_drawer sponge green_drawer)
    (on_rack brown_bowl rack)
    (on_rack orange_bowl rack)
    (on_table apple table)
    (on_table milk_cup table)
    (on_table spatula table)
    (on_table tea_towel table))
  (:goal (and
    (clean counter)
    (drawer_closed green_drawer)
    (filled orange_bowl)
    (folded tea_towel)
    (in_drawer sponge green_drawer)
    (stirred brown_bowl))))
