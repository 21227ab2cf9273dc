(define (problem desktop-25)
  (:domain meta)
  (:objects
    sponge - cloth
    brown_drawer - drawer
    paper_box scissors tape - item
    middle_spot right_corner - spot
    desk - surface)
  (:init
    (at paper_box right_corner)
    (dirty desk)
    (drawer_closed brown_drawer)
    (flat sponge)
    (hand_free)
    (inside scissors brown_drawer)
    (inside tape brown_drawer)
    (on_table sponge))
  (:goal (and
    (at paper_box middle_spot)
    (clean desk)
    (on_table scissors))))
