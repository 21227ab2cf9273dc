(define (problem kitchen-01)
  (:domain skills)
  (:objects
    orange_bowl - bowl
    towel - cloth
    yellow_drawer - drawer
    corn - food
    lid - lid
    pot - pot
    rack - rack
    table - table)
  (:init
    (dirty table)
    (drawer_closed yellow_drawer)
    (flat towel)
    (hand_free)
    (in_drawer towel yellow_drawer)
    (in_pot corn pot)
    (lid_on lid pot))
  (:goal (and
    (clean table)
    (drawer_closed yellow_drawer)
    (in_bowl corn orange_bowl)
    (in_drawer towel yellow_drawer))))
