(define (problem kitchen-06)
  (:domain skills)
  (:objects
    orange_bowl - bowl
    sponge tea_towel - cloth
    green_drawer - drawer
    rack - rack
    counter - surface
    table - table
    fork - tool
    whisk - utensil)
  (:init
    (dirty counter)
    (drawer_closed green_drawer)
    (flat sponge)
    (flat tea_towel)
    (hand_free)
    (in_drawer sponge green_drawer)
    (in_drawer whisk green_drawer)
    (on_rack orange_bowl rack)
    (on_table fork table)
    (on_table tea_towel table))
  (:goal (and
    (clean counter)
    (drawer_closed green_drawer)
    (in_drawer sponge green_drawer)
    (scrunched tea_towel)
    (stirred orange_bowl))))
