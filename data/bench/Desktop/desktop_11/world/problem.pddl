(define (problem desktop-11)
  (:domain skills)
  (:objects
    folder - book
    crate - box
    form letter receipt - document
    pink_drawer red_drawer - drawer
    left_corner middle_spot - spot
    bookend - support
    desk - table
    calculator eraser ruler scissors - tool)
  (:init
    (at crate left_corner)
    (drawer_closed pink_drawer)
    (drawer_closed red_drawer)
    (hand_free)
    (in_drawer calculator pink_drawer)
    (in_drawer eraser pink_drawer)
    (in_drawer folder red_drawer)
    (in_drawer ruler red_drawer)
    (on_table form desk)
    (on_table letter desk)
    (on_table receipt desk)
    (on_table scissors desk))
  (:goal (and
    (at crate middle_spot)
    (drawer_closed red_drawer)
    (in_drawer form red_drawer)
    (in_drawer letter red_drawer)
    (in_drawer receipt red_drawer)
    (in_drawer scissors red_drawer)
    (leaning folder bookend)
    (on_table calculator desk))))
