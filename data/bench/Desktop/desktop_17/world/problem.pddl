(define (problem desktop-17)
  (:domain skills)
  (:objects
    book - book
    cloth shirt - cloth
    green_drawer - drawer
    bookend - support
    desk - table
    calculator ruler tape - tool)
  (:init
    (dirty desk)
    (drawer_closed green_drawer)
    (flat cloth)
    (flat shirt)
    (hand_free)
    (in_drawer calculator green_drawer)
    (on_table book desk)
    (on_table cloth desk)
    (on_table ruler desk)
    (on_table shirt desk)
    (on_table tape desk))
  (:goal (and
    (clean desk)
    (folded shirt)
    (in_drawer tape green_drawer)
    (leaning book bookend)
    (on_table calculator desk))))
