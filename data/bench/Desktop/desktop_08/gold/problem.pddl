(define (problem desktop-08)
  (:domain meta)
  (:objects
    sponge - cloth
    white_drawer - drawer
    letter pen receipt ruler scissors - item
    desk - surface)
  (:init
    (dirty desk)
    (drawer_closed white_drawer)
    (flat sponge)
    (hand_free)
    (inside pen white_drawer)
    (on_table letter)
    (on_table receipt)
    (on_table ruler)
    (on_table scissors)
    (on_table sponge))
  (:goal (and
    (clean desk)
    (drawer_closed white_drawer)
    (inside letter white_drawer)
    (inside receipt white_drawer)
    (inside ruler white_drawer)
    (on_table pen))))
