(define (problem desktop-25)
  (:domain skills)
  (:objects
    paper_box - box
    sponge - cloth
    brown_drawer - drawer
    middle_spot right_corner - spot
    desk - table
    scissors tape - tool)
  (:init
    (at paper_box right_corner)
    (dirty desk)
    (drawer_closed brown_drawer)
    (flat sponge)
    (hand_free)
    (in_drawer scissors brown_drawer)
    (in_drawer tape brown_drawer)
    (on_table sponge desk))
  (:goal (and
    (at paper_box middle_spot)
    (clean desk)
    (on_table scissors desk))))
