(define (problem desktop-12)
  (:domain meta)
  (:objects
    sponge - cloth
    brown_drawer green_drawer - drawer
    box eraser pen - item
    left_corner middle_spot - spot
    desk - surface)
  (:init
    (at box middle_spot)
    (dirty desk)
    (drawer_closed brown_drawer)
    (drawer_closed green_drawer)
    (flat sponge)
    (hand_free)
    (inside eraser brown_drawer)
    (inside sponge green_drawer)
    (on_table pen))
  (:goal (and
    (at box left_corner)
    (clean desk)
    (drawer_closed green_drawer)
    (inside sponge green_drawer)
    (on_table eraser))))
