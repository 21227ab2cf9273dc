(define (problem kitchen-06)
  (:domain meta)
  (:objects
    orange_bowl - bowl
    sponge tea_towel - cloth
    green_drawer - drawer
    fork whisk - item
    rack - rack
    counter table - surface)
  (:init
    (clean table)
    (dirty counter)
    (drawer_closed green_drawer)
    (flat sponge)
    (flat tea_towel)
    (hand_free)
    (inside sponge green_drawer)
    (inside whisk green_drawer)
    (on_rack orange_bowl rack)
    (on_table fork)
    (on_table tea_towel))
  (:goal (and
    (clean counter)
    (drawer_closed green_drawer)
    (inside sponge green_drawer)
    (scrunched tea_towel)
    (stirred orange_bowl))))
