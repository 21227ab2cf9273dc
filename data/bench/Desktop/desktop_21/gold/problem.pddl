(define (problem desktop-21)
  (:domain meta)
  (:objects
    napkin - cloth
    purple_drawer - drawer
    box calculator notebook ruler scissors - item
    middle_spot right_corner - spot
    desk - surface)
  (:init
    (at box right_corner)
    (clean desk)
    (drawer_closed purple_drawer)
    (flat napkin)
    (hand_free)
    (inside calculator purple_drawer)
    (inside ruler purple_drawer)
    (inside scissors purple_drawer)
    (on_table napkin)
    (on_table notebook))
  (:goal (and
    (at box middle_spot)
    (drawer_closed purple_drawer)
    (folded napkin)
    (inside notebook purple_drawer)
    (on_table ruler))))
