(define (problem desktop-13)
  (:domain meta)
  (:objects
    napkin - cloth
    orange_drawer white_drawer yellow_drawer - drawer
    form letter notebook pen report ruler tape - item
    desk - surface)
  (:init
    (clean desk)
    (drawer_closed orange_drawer)
    (drawer_closed white_drawer)
    (drawer_closed yellow_drawer)
    (flat napkin)
    (hand_free)
    (inside pen white_drawer)
    (inside ruler orange_drawer)
    (inside tape yellow_drawer)
    (on_table form)
    (on_table letter)
    (on_table napkin)
    (on_table notebook)
    (on_table report))
  (:goal (and
    (drawer_closed white_drawer)
    (drawer_closed yellow_drawer)
    (folded napkin)
    (inside form white_drawer)
    (inside letter white_drawer)
    (inside notebook yellow_drawer)
    (inside report white_drawer)
    (on_table ruler))))
