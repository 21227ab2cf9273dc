(define (problem desktop-14)
  (:domain skills)
  (:objects
    paper_box - box
    tea_towel - cloth
    letter report - document
    black_drawer - drawer
    middle_spot right_corner - spot
    desk - table
    eraser scissors - tool)
  (:init
    (at paper_box right_corner)
    (drawer_closed black_drawer)
    (flat tea_towel)
    (hand_free)
    (on_table eraser desk)
    (on_table letter desk)
    (on_table report desk)
    (on_table scissors desk)
    (on_table tea_towel desk))
  (:goal (and
    (at paper_box middle_spot)
    (drawer_closed black_drawer)
    (folded tea_towel)
    (in_drawer eraser black_drawer)
    (in_drawer letter black_drawer)
    (in_drawer report black_drawer))))
