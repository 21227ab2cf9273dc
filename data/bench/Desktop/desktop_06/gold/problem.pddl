(define (problem desktop-06)
  (:domain meta)
  (:objects
    napkin - cloth
    brown_drawer red_drawer white_drawer - drawer
    invoice notebook report ruler scissors - item
    desk - surface)
  (:init
    (clean desk)
    (drawer_closed brown_drawer)
    (drawer_closed red_drawer)
    (drawer_closed white_drawer)
    (flat napkin)
    (hand_free)
    (inside scissors brown_drawer)
    (on_table invoice)
    (on_table napkin)
    (on_table notebook)
    (on_table report)
    (on_table ruler))
  (:goal (and
    (drawer_closed red_drawer)
    (drawer_closed white_drawer)
    (folded napkin)
    (inside invoice red_drawer)
    (inside notebook white_drawer)
    (inside report red_drawer)
    (on_table scissors))))
