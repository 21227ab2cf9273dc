(define (problem desktop-09)
  (:domain skills)
  (:objects
    notebook - book
    paper_box - box
    tea_towel - cloth
    invoice letter receipt - document
    orange_drawer - drawer
    left_corner right_corner - spot
    desk - table
    eraser pen - tool)
  (:init
    (at paper_box right_corner)
    (drawer_closed orange_drawer)
    (flat tea_towel)
    (hand_free)
    (in_drawer eraser orange_drawer)
    (in_drawer notebook orange_drawer)
    (in_drawer pen orange_drawer)
    (on_table invoice desk)
    (on_table letter desk)
    (on_table receipt desk)
    (on_table tea_towel desk))
  (:goal (and
    (at paper_box left_corner)
    (drawer_closed orange_drawer)
    (folded tea_towel)
    (in_drawer invoice orange_drawer)
    (in_drawer letter orange_drawer)
    (in_drawer receipt orange_drawer)
    (on_table eraser desk))))
