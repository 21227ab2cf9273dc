(define (problem desktop-10)
  (:domain meta)
  (:objects
    cloth - cloth
    green_drawer orange_drawer - drawer
    invoice pen receipt report scissors - item
    desk - surface)
  (:init
    (dirty desk)
    (drawer_closed green_drawer)
    (drawer_closed orange_drawer)
    (flat cloth)
    (hand_free)
    (inside scissors green_drawer)
    (on_table cloth)
    (on_table invoice)
    (on_table pen)
    (on_table receipt)
    (on_table report))
  (:goal (and
    (clean desk)
    (drawer_closed green_drawer)
    (inside invoice green_drawer)
    (inside pen orange_drawer)
    (inside receipt green_drawer)
    (inside report green_drawer))))
