(define (problem desktop-14)
  (:domain meta)
  (:objects
    tea_towel - cloth
    black_drawer - drawer
    eraser letter paper_box report scissors - item
    middle_spot right_corner - spot
    desk - surface)
  (:init
    (at paper_box right_corner)
    (clean desk)
    (drawer_closed black_drawer)
    (flat tea_towel)
    (hand_free)
    (on_table eraser)
    (on_table letter)
    (on_table report)
    (on_table scissors)
    (on_table tea_towel))
  (:goal (and
    (at paper_box middle_spot)
    (drawer_closed black_drawer)
    (folded tea_towel)
    (inside eraser black_drawer)
    (inside letter black_drawer)
    (inside report black_drawer))))
