(define (problem desktop-15)
  (:domain meta)
  (:objects
    cloth - cloth
    black_drawer blue_drawer - drawer
    crate letter pen report tape - item
    left_corner right_corner - spot
    desk - surface)
  (:init
    (at crate right_corner)
    (dirty desk)
    (drawer_closed black_drawer)
    (drawer_closed blue_drawer)
    (flat cloth)
    (hand_free)
    (inside tape black_drawer)
    (on_table cloth)
    (on_table letter)
    (on_table pen)
    (on_table report))
  (:goal (and
    (at crate left_corner)
    (clean desk)
    (drawer_closed blue_drawer)
    (inside letter blue_drawer)
    (inside report blue_drawer)
    (on_table tape))))
