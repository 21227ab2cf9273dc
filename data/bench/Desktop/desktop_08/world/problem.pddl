(define (problem desktop-08)
  (:domain skills)
  (:objects
    sponge - cloth
    letter receipt - document
    white_drawer - drawer
    desk - table
    pen ruler scissors - tool)
  (:init
    (dirty desk)
    (drawer_closed white_drawer)
    (flat sponge)
    (hand_free)
    (in_drawer pen white_drawer)
    (on_table letter desk)
    (on_table receipt desk)
    (on_table ruler desk)
    (on_table scissors desk)
    (on_table sponge desk))
  (:goal (and
    (clean desk)
    (drawer_closed white_drawer)
    (in_drawer letter white_drawer)
    (in_drawer receipt white_drawer)
    (in_drawer ruler white_drawer)
    (on_table pen desk))))
