(define (problem desktop-15)
  (:domain skills)
  (:objects
    crate - box
    cloth - cloth
    letter report - document
    black_drawer blue_drawer - drawer
    left_corner right_corner - spot
    desk - table
    pen tape - tool)
  (:init
    (at crate right_corner)
    (dirty desk)
    (drawer_closed black_drawer)
    (drawer_closed blue_drawer)
    (flat cloth)
    (hand_free)
    (in_drawer tape black_drawer)
    (on_table cloth desk)
    (on_table letter desk)
    (on_table pen desk)
    (on_table report desk))
  (:goal (and
    (at crate left_corner)
    (clean desk)
    (drawer_closed blue_drawer)
    (in_drawer letter blue_drawer)
    (in_drawer report blue_drawer)
    (on_table tape desk))))
