(define (problem desktop-24)
  (:domain meta)
  (:objects
    rag shirt - cloth
    brown_drawer - drawer
    calculator eraser letter notebook report - item
    desk - surface)
  (:init
    (dirty desk)
    (drawer_closed brown_drawer)
    (flat rag)
    (flat shirt)
    (hand_free)
    (inside calculator brown_drawer)
    (on_table eraser)
    (on_table letter)
    (on_table notebook)
    (on_table rag)
    (on_table report)
    (on_table shirt))
  (:goal (and
    (clean desk)
    (drawer_closed brown_drawer)
    (folded shirt)
    (inside letter brown_drawer)
    (inside notebook brown_drawer)
    (inside report brown_drawer))))
