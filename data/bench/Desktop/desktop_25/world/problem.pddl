(define (problem desktop-25)
  (:domain skills)
  (:objects
    paper_box - box
    cloth napkin - cloth
    invoice letter report - document
    blue_drawer green_drawer - drawer
    left_corner middle_spot - spot
    desk - table
    pen ruler stapler - tool)
  (:init
    (at paper_box middle_spot)
    (dirty desk)
    (drawer_closed blue_drawer)
    (drawer_closed green_drawer)
    (flat cloth)
    (flat napkin)
    (hand_free)
    (in_drawer cloth blue_drawer)
    (in_drawer stapler green_drawer)
    (on_table invoice desk)
    (on_table letter desk)
    (on_table napkin desk)
    (on_table pen desk)
    (on_table report desk)
    (on_table ruler desk))
  (:goal (and
    (at paper_box left_corner)
    (clean desk)
    (drawer_closed blue_drawer)
    (drawer_closed green_drawer)
    (folded napkin)
    (in_drawer cloth blue_drawer)
    (in_drawer invoice blue_drawer)
    (in_drawer letter blue_drawer)
    (in_drawer pen green_drawer)
    (in_drawer report blue_drawer)
    (on_table stapler desk))))
