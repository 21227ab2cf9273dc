(define (problem kitchen-05)
  (:domain skills)
  (:objects
    pink_bowl - bowl
    napkin - cloth
    glass mug - cup
    blue_drawer - drawer
    rack - rack
    table - table
    knife - tool
    whisk - utensil)
  (:init
    (drawer_closed blue_drawer)
    (flat napkin)
    (hand_free)
    (in_drawer knife blue_drawer)
    (in_drawer whisk blue_drawer)
    (on_rack mug rack)
    (on_rack pink_bowl rack)
    (on_table glass table)
    (on_table napkin table))
  (:goal (and
    (on_rack glass rack)
    (scrunched napkin)
    (stirred pink_bowl))))
