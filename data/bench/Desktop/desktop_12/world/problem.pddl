(define (problem desktop-12)
  (:domain skills)
  (:objects
    box - box
    sponge - cloth
    brown_drawer green_drawer - drawer
    left_corner middle_spot - spot
    desk - table
    eraser pen - tool)
  (:init
    (at box middle_spot)
    (dirty desk)
    (drawer_closed brown_drawer)
    (drawer_closed green_drawer)
    (flat sponge)
    (hand_free)
    (in_drawer eraser brown_drawer)
    (in_drawer sponge green_drawer)
    (on_table pen desk))
  (:goal (and
    (at box left_corner)
    (clean desk)
    (drawer_closed green_drawer)
    (in_drawer sponge green_drawer)
    (on_table eraser desk))))
