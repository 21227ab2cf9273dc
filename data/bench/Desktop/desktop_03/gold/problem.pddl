(define (problem desktop-03)
  (:domain meta)
  (:objects
    sponge - cloth
    blue_drawer purple_drawer - drawer
    calculator pen tape - item
    desk - surface)
  (:init
    (dirty desk)
    (drawer_closed blue_drawer)
    (drawer_closed purple_drawer)
    (flat sponge)
    (hand_free)
    (inside pen purple_drawer)
    (inside sponge blue_drawer)
    (inside tape purple_drawer)
    (on_table calculator))
  (:goal (and
    (clean desk)
    (drawer_closed blue_drawer)
    (inside calculator blue_drawer)
    (inside sponge blue_drawer)
    (on_table tape))))
