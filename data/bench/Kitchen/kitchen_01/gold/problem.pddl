(define (problem kitchen-01)
  (:domain meta)
  (:objects
    orange_bowl - bowl
    towel - cloth
    yellow_drawer - drawer
    corn - item
    lid - lid
    pot - pot
    rack - rack
    table - surface)
  (:init
    (dirty table)
    (drawer_closed yellow_drawer)
    (flat towel)
    (hand_free)
    (inside towel yellow_drawer)
    (inside_pot corn pot)
    (lid_on lid pot))
  (:goal (and
    (clean table)
    (drawer_closed yellow_drawer)
    (in_bowl corn orange_bowl)
    (inside towel yellow_drawer))))
