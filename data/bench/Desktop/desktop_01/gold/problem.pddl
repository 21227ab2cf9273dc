(define (problem desktop-01)
  (:domain meta)
  (:objects
    cloth - cloth
    white_drawer - drawer
    crate eraser invoice letter pen receipt stapler - item
    left_corner right_corner - spot
    desk - surface)
  (:init
    (at crate left_corner)
    (dirty desk)
    (drawer_closed white_drawer)
    (flat cloth)
    (hand_free)
    (inside cloth white_drawer)
    (inside eraser white_drawer)
    (inside stapler white_drawer)
    (on_table invoice)
    (on_table letter)
    (on_table pen)
    (on_table receipt))
  (:goal (and
    (at crate right_corner)
    (clean desk)
    (drawer_closed white_drawer)
    (inside cloth white_drawer)
    (inside invoice white_drawer)
    (inside letter white_drawer)
    (inside receipt white_drawer)
    (on_table stapler))))
