(define (problem desktop-07)
  (:domain meta)
  (:objects
    rag - cloth
    purple_drawer white_drawer - drawer
    eraser form letter notebook receipt stapler - item
    desk - surface)
  (:init
    (dirty desk)
    (drawer_closed purple_drawer)
    (drawer_closed white_drawer)
    (flat rag)
    (hand_free)
    (inside eraser purple_drawer)
    (inside stapler purple_drawer)
    (on_table form)
    (on_table letter)
    (on_table notebook)
    (on_table rag)
    (on_table receipt))
  (:goal (and
    (clean desk)
    (drawer_closed purple_drawer)
    (inside form purple_drawer)
    (inside letter purple_drawer)
    (inside notebook white_drawer)
    (inside receipt purple_drawer)
    (on_table eraser))))
