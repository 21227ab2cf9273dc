(define (problem desktop-02)
  (:domain meta)
  (:objects
    sponge - cloth
    orange_drawer - drawer
    eraser form letter paper_box receipt stapler tape - item
    middle_spot right_corner - spot
    desk - surface)
  (:init
    (at paper_box middle_spot)
    (dirty desk)
    (drawer_closed orange_drawer)
    (flat sponge)
    (hand_free)
    (inside stapler orange_drawer)
    (on_table eraser)
    (on_table form)
    (on_table letter)
    (on_table receipt)
    (on_table sponge)
    (on_table tape))
  (:goal (and
    (at paper_box right_corner)
    (clean desk)
    (drawer_closed orange_drawer)
    (inside eraser orange_drawer)
    (inside form orange_drawer)
    (inside letter orange_drawer)
    (inside receipt orange_drawer))))
