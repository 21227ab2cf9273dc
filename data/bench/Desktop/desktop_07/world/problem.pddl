(define (problem desktop-07)
  (:domain skills)
  (:objects
    notebook - book
    rag - cloth
    form letter receipt - document
    purple_drawer white_drawer - drawer
    desk - table
    eraser stapler - tool)
  (:init
    (dirty desk)
    (drawer_closed purple_drawer)
    (drawer_closed white_drawer)
    (flat rag)
    (hand_free)
    (in_drawer eraser purple_drawer)
    (in_drawer stapler purple_drawer)
    (on_table form desk)
    (on_table letter desk)
    (on_table notebook desk)
    (on_table rag desk)
    (on_table receipt desk))
  (:goal (and
    (clean desk)
    (drawer_closed purple_drawer)
    (in_drawer form purple_drawer)
    (in_drawer letter purple_drawer)
    (in_drawer notebook white_drawer)
    (in_drawer receipt purple_drawer)
    (on_table eraser desk))))
