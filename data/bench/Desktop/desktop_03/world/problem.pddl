(define (problem desktop-03)
  (:domain skills)
  (:objects
    sponge - cloth
    blue_drawer purple_drawer - drawer
    desk - table
    calculator pen tape - tool)
  (:init
    (dirty desk)
    (drawer_closed blue_drawer)
    (drawer_closed purple_drawer)
    (flat sponge)
    (hand_free)
    (in_drawer pen purple_drawer)
    (in_drawer sponge blue_drawer)
    (in_drawer tape purple_drawer)
    (on_table calculator desk))
  (:goal (and
    (clean desk)
    (drawer_closed blue_drawer)
    (in_drawer calculator blue_drawer)
    (in_drawer sponge blue_drawer)
    (on_table tape desk))))
