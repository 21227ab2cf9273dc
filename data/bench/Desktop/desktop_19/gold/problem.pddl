(define (problem desktop-19)
  (:domain meta)
  (:objects
    shirt sponge - cloth
    black_drawer - drawer
    calculator eraser pen ruler - item
    desk - surface)
  (:init
    (dirty desk)
    (drawer_closed black_drawer)
    (flat shirt)
    (flat sponge)
    (hand_free)
    (inside calculator black_drawer)
    (inside eraser black_drawer)
    (on_table pen)
    (on_table ruler)
    (on_table shirt)
    (on_table sponge))
  (:goal (and
    (clean desk)
    (folded shirt)
    (inside pen black_drawer)
    (on_table calculator))))
