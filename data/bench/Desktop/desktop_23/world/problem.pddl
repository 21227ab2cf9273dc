(define (problem desktop-23)
  (:domain skills)
  (:objects
    folder - book
    paper_box - box
    sponge tissue - cloth
    purple_drawer - drawer
    left_corner middle_spot - spot
    bookend - support
    desk - table
    pen - tool)
  (:init
    (at paper_box middle_spot)
    (dirty desk)
    (drawer_closed purple_drawer)
    (flat sponge)
    (flat tissue)
    (hand_free)
    (in_drawer pen purple_drawer)
    (in_drawer sponge purple_drawer)
    (on_table folder desk)
    (on_table tissue desk))
  (:goal (and
    (at paper_box left_corner)
    (clean desk)
    (drawer_closed purple_drawer)
    (folded tissue)
    (in_drawer sponge purple_drawer)
    (leaning folder bookend))))
