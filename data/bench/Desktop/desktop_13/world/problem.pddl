(define (problem desktop-13)
  (:domain skills)
  (:objects
    notebook - book
    napkin - cloth
    form letter report - document
    orange_drawer white_drawer yellow_drawer - drawer
    desk - table
    pen ruler tape - tool)
  (:init
    (drawer_closed orange_drawer)
    (drawer_closed white_drawer)
    (drawer_closed yellow_drawer)
    (flat napkin)
    (hand_free)
    (in_drawer pen white_drawer)
    (in_drawer ruler orange_drawer)
    (in_drawer tape yellow_drawer)
    (on_table form desk)
    (on_table letter desk)
    (on_table napkin desk)
    (on_table notebook desk)
    (on_table report desk))
  (:goal (and
    (drawer_closed white_drawer)
    (drawer_closed yellow_drawer)
    (folded napkin)
    (in_drawer form white_drawer)
    (in_drawer letter white_drawer)
    (in_drawer notebook yellow_drawer)
    (in_drawer report white_drawer)
    (on_table ruler desk))))
