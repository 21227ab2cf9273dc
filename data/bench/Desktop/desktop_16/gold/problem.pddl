(define (problem desktop-16)
  (:domain meta)
  (:objects
    tea_towel - cloth
    blue_drawer purple_drawer - drawer
    invoice notebook receipt stapler tape - item
    desk - surface)
  (:init
    (clean desk)
    (drawer_closed blue_drawer)
    (drawer_closed purple_drawer)
    (flat tea_towel)
    (hand_free)
    (inside notebook purple_drawer)
    (on_table invoice)
    (on_table receipt)
    (on_table stapler)
    (on_table tape)
    (on_table tea_towel))
  (:goal (and
    (drawer_closed blue_drawer)
    (inside invoice blue_drawer)
    (inside receipt blue_drawer)
    (inside tape purple_drawer)
    (scrunched tea_towel))))
