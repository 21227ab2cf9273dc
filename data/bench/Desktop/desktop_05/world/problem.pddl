(define (problem desktop-05)
  (:domain skills)
  (:objects
    manual - book
    towel - cloth
    letter receipt - document
    orange_drawer red_drawer - drawer
    bookend - support
    desk - table
    eraser pen stapler - tool)
  (:init
    (dirty desk)
    (drawer_closed orange_drawer)
    (drawer_closed red_drawer)
    (flat towel)
    (hand_free)
    (in_drawer eraser red_drawer)
    (in_drawer manual red_drawer)
    (in_drawer pen red_drawer)
    (in_drawer towel orange_drawer)
    (on_table letter desk)
    (on_table receipt desk)
    (on_table stapler desk))
  (:goal (and
    (clean desk)
    (drawer_closed orange_drawer)
    (in_drawer letter orange_drawer)
    (in_drawer receipt orange_drawer)
    (in_drawer stapler orange_drawer)
    (in_drawer towel orange_drawer)
    (leaning manual bookend))))
