(define (problem desktop-19)
  (:domain skills)
  (:objects
    shirt sponge - cloth
    black_drawer - drawer
    desk - table
    calculator eraser pen ruler - tool)
  (:init
    (dirty desk)
    (drawer_closed black_drawer)
    (flat shirt)
    (flat sponge)
    (hand_free)
    (in_drawer calculator black_drawer)
    (in_drawer eraser black_drawer)
    (on_table pen desk)
    (on_table ruler desk)
    (on_table shirt desk)
    (on_table sponge desk))
  (:goal (and
    (clean desk)
    (folded shirt)
    (in_drawer pen black_drawer)
    (on_table calculator desk))))
