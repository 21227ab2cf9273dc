(define (problem desktop-22)
  (:domain meta)
  (:objects
    sponge tissue - cloth
    red_drawer - drawer
    pen tape - item
    desk - surface)
  (:init
    (dirty desk)
    (drawer_closed red_drawer)
    (flat sponge)
    (flat tissue)
    (hand_free)
    (inside sponge red_drawer)
    (on_table pen)
    (on_table tape)
    (on_table tissue))
  (:goal (and
    (clean desk)
    (drawer_closed red_drawer)
    (inside tape red_drawer)
    (scrunched tissue))))
