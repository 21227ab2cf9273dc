(define (problem desktop-24)
  (:domain skills)
  (:objects
    notebook - book
    rag shirt - cloth
    letter report - document
    brown_drawer - drawer
    desk - table
    calculator eraser - tool)
  (:init
    (dirty desk)
    (drawer_closed brown_drawer)
    (flat rag)
    (flat shirt)
    (hand_free)
    (in_drawer calculator brown_drawer)
    (on_table eraser desk)
    (on_table letter desk)
    (on_table notebook desk)
    (on_table rag desk)
    (on_table report desk)
    (on_table shirt desk))
  (:goal (and
    (clean desk)
    (drawer_closed brown_drawer)
    (folded shirt)
    (in_drawer letter brown_drawer)
    (in_drawer notebook brown_drawer)
    (in_drawer report brown_drawer))))
