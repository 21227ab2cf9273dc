(define (problem desktop-21)
  (:domain skills)
  (:objects
    notebook - book
    box - box
    napkin - cloth
    purple_drawer - drawer
    middle_spot right_corner - spot
    desk - table
    calculator ruler scissors - tool)
  (:init
    (at box right_corner)
    (drawer_closed purple_drawer)
    (flat napkin)
    (hand_free)
    (in_drawer calculator purple_drawer)
    (in_drawer ruler purple_drawer)
    (in_drawer scissors purple_drawer)
    (on_table napkin desk)
    (on_table notebook desk))
  (:goal (and
    (at box middle_spot)
    (drawer_closed purple_drawer)
    (folded napkin)
    (in_drawer notebook purple_drawer)
    (on_table ruler desk))))
