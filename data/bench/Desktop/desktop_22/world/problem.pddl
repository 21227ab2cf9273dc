(define (problem desktop-22)
  (:domain skills)
  (:objects
    sponge tissue - cloth
    red_drawer - drawer
    desk - table
    pen tape - tool)
  (:init
    (dirty desk)
    (drawer_closed red_drawer)
    (flat sponge)
    (flat tissue)
    (hand_free)
    (in_drawer sponge red_drawer)
    (on_table pen desk)
    (on_table tape desk)
    (on_table tissue desk))
  (:goal (and
    (clean desk)
    (drawer_closed red_drawer)
    (in_drawer tape red_drawer)
    (scrunched tissue))))
