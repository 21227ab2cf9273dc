(define (problem desktop-10)
  (:domain skills)
  (:objects
    cloth - cloth
    invoice receipt report - document
    green_drawer orange_drawer - drawer
    desk - table
    pen scissors - tool)
  (:init
    (dirty desk)
    (drawer_closed green_drawer)
    (drawer_closed orange_drawer)
    (flat cloth)
    (hand_free)
    (in_drawer scissors green_drawer)
    (on_table cloth desk)
    (on_table invoice desk)
    (on_table pen desk)
    (on_table receipt desk)
    (on_table report desk))
  (:goal (and
    (clean desk)
    (drawer_closed green_drawer)
    (in_drawer invoice green_drawer)
    (in_drawer pen orange_drawer)
    (in_drawer receipt green_drawer)
    (in_drawer report green_drawer))))
