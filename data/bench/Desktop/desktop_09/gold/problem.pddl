(define (problem desktop-09)
  (:domain meta)
  (:objects
    tea_towel - cloth
    orange_drawer - drawer
    eraser invoice letter notebook paper_box pen receipt - item
    left_corner right_corner - spot
    desk - surface)
  (:init
    (at paper_box right_corner)
    (clean desk)
    (drawer_closed orange_drawer)
    (flat tea_towel)
    (hand_free)
    (inside eraser orange_drawer)
    (inside notebook orange_drawer)
    (inside pen orange_drawer)
    (on_table invoice)
    (on_table letter)
    (on_table receipt)
    (on_table tea_towel))
  (:goal (and
    (at paper_box left_corner)
    (drawer_closed orange_drawer)
    (folded tea_towel)
    (inside invoice orange_drawer)
    (inside letter orange_drawer)
    (inside receipt orange_drawer)
    (on_table eraser))))
