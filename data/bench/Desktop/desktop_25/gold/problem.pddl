(define (problem desktop-25)
  (:domain meta)
  (:objects
    cloth napkin - cloth
    blue_drawer green_drawer - drawer
    invoice letter paper_box pen report ruler stapler - item
    left_corner middle_spot - spot
    desk - surface)
  (:init
    (at paper_box middle_spot)
    (dirty desk)
    (drawer_closed blue_drawer)
    (drawer_closed green_drawer)
    (flat cloth)
    (flat napkin)
    (hand_free)
    (inside cloth blue_drawer)
    (inside stapler green_drawer)
    (on_table invoice)
    (on_table letter)
    (on_table napkin)
    (on_table pen)
    (on_table report)
    (on_table ruler))
  (:goal (and
    (at paper_box left_corner)
    (clean desk)
    (drawer_closed blue_drawer)
    (drawer_closed green_drawer)
    (folded napkin)
    (inside cloth blue_drawer)
    (inside invoice blue_drawer)
    (inside letter blue_drawer)
    (inside pen green_drawer)
    (inside report blue_drawer)
    (on_table stapler))))
