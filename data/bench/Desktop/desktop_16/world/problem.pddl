(define (problem desktop-16)
  (:domain skills)
  (:objects
    notebook - book
    tea_towel - cloth
    invoice receipt - document
    blue_drawer purple_drawer - drawer
    desk - table
    stapler tape - tool)
  (:init
    (drawer_closed blue_drawer)
    (drawer_closed purple_drawer)
    (flat tea_towel)
    (hand_free)
    (in_drawer notebook purple_drawer)
    (on_table invoice desk)
    (on_table receipt desk)
    (on_table stapler desk)
    (on_table tape desk)
    (on_table tea_towel desk))
  (:goal (and
    (drawer_closed blue_drawer)
    (in_drawer invoice blue_drawer)
    (in_drawer receipt blue_drawer)
    (in_drawer tape purple_drawer)
    (scrunched tea_towel))))
