(define (problem desktop-02)
  (:domain skills)
  (:objects
    paper_box - box
    sponge - cloth
    form letter receipt - document
    orange_drawer - drawer
    middle_spot right_corner - spot
    desk - table
    eraser stapler tape - tool)
  (:init
    (at paper_box middle_spot)
    (dirty desk)
    (drawer_closed orange_drawer)
    (flat sponge)
    (hand_free)
    (in_drawer stapler orange_drawer)
    (on_table eraser desk)
    (on_table form desk)
    (on_table letter desk)
    (on_table receipt desk)
    (on_table sponge desk)
    (on_table tape desk))
  (:goal (and
    (at paper_box right_corner)
    (clean desk)
    (drawer_closed orange_drawer)
    (in_drawer eraser orange_drawer)
    (in_drawer form orange_drawer)
    (in_drawer letter orange_drawer)
    (in_drawer receipt orange_drawer))))
