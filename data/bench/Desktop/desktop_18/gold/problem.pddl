(define (problem desktop-18)
  (:domain meta)
  (:objects
    tissue - cloth
    blue_drawer - drawer
    calculator notebook paper_box stapler - item
    left_corner right_corner - spot
    desk - surface)
  (:init
    (at paper_box right_corner)
    (clean desk)
    (drawer_closed blue_drawer)
    (flat tissue)
    (hand_free)
    (inside calculator blue_drawer)
    (on_table notebook)
    (on_table stapler)
    (on_table tissue))
  (:goal (and
    (at paper_box left_corner)
    (on_table calculator)
    (scrunched tissue))))
