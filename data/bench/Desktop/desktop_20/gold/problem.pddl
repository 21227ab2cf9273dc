(define (problem desktop-20)
  (:domain meta)
  (:objects
    sponge - cloth
    black_drawer - drawer
    crate pen stapler tape - item
    left_corner middle_spot - spot
    desk - surface)
  (:init
    (at crate left_corner)
    (dirty desk)
    (drawer_closed black_drawer)
    (flat sponge)
    (hand_free)
    (inside pen black_drawer)
    (on_table sponge)
    (on_table stapler)
    (on_table tape))
  (:goal (and
    (at crate middle_spot)
    (clean desk)
    (drawer_closed black_drawer)
    (inside stapler black_drawer))))
