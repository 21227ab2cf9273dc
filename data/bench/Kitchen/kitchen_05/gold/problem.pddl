(define (problem kitchen-05)
  (:domain meta)
  (:objects
    pink_bowl - bowl
    napkin - cloth
    blue_drawer - drawer
    glass knife mug whisk - item
    rack - rack
    table - surface)
  (:init
    (clean table)
    (drawer_closed blue_drawer)
    (flat napkin)
    (hand_free)
    (inside knife blue_drawer)
    (inside whisk blue_drawer)
    (on_rack mug rack)
    (on_rack pink_bowl rack)
    (on_table glass)
    (on_table napkin))
  (:goal (and
    (on_rack glass rack)
    (scrunched napkin)
    (stirred pink_bowl))))
