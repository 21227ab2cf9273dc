(define (problem desktop-18)
  (:domain skills)
  (:objects
    notebook - book
    paper_box - box
    tissue - cloth
    blue_drawer - drawer
    left_corner right_corner - spot
    desk - table
    calculator stapler - tool)
  (:init
    (at paper_box right_corner)
    (drawer_closed blue_drawer)
    (flat tissue)
    (hand_free)
    (in_drawer calculator blue_drawer)
    (on_table notebook desk)
    (on_table stapler desk)
    (on_table tissue desk))
  (:goal (and
    (at paper_box left_corner)
    (on_table calculator desk)
    (scrunched tissue))))
