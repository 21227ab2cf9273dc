(define (problem desktop-20)
  (:domain skills)
  (:objects
    crate - box
    sponge - cloth
    black_drawer - drawer
    left_corner middle_spot - spot
    desk - table
    pen stapler tape - tool)
  (:init
    (at crate left_corner)
    (dirty desk)
    (drawer_closed black_drawer)
    (flat sponge)
    (hand_free)
    (in_drawer pen black_drawer)
    (on_table sponge desk)
    (on_table stapler desk)
    (on_table tape desk))
  (:goal (and
    (at crate middle_spot)
    (clean desk)
    (drawer_closed black_drawer)
    (in_drawer stapler black_drawer))))
