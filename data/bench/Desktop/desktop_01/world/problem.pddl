(define (problem desktop-01)
  (:domain skills)
  (:objects
    crate - box
    cloth - cloth
    invoice letter receipt - document
    white_drawer - drawer
    left_corner right_corner - spot
    desk - table
    eraser pen stapler - tool)
  (:init
    (at crate left_corner)
    (dirty desk)
    (drawer_closed white_drawer)
    (flat cloth)
    (hand_free)
    (in_drawer cloth white_drawer)
    (in_drawer eraser white_drawer)
    (in_drawer stapler white_drawer)
    (on_table invoice desk)
    (on_table letter desk)
    (on_table pen desk)
    (on_table receipt desk))
  (:goal (and
    (at crate right_corner)
    (clean desk)
    (drawer_closed white_drawer)
    (in_drawer cloth white_drawer)
    (in_drawer invoice white_drawer)
    (in_drawer letter white_drawer)
    (in_drawer receipt white_drawer)
    (on_table stapler desk))))
