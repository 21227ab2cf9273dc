; The demo task of `unidomain demo` in the vocabulary of the shipped meta-domain (data/meta).
; Oracle grounding plans from this problem without any model call.
(define (problem corn-towel)
  (:domain meta)
  (:objects
    corn - item
    lid - lid
    orange_bowl - bowl
    pot - pot
    rack - rack
    table - surface
    towel - cloth
    yellow_drawer - drawer)
  (:init
    (dirty table)
    (drawer_closed yellow_drawer)
    (hand_free)
    (inside towel yellow_drawer)
    (inside_pot corn pot)
    (lid_on lid pot)
    (on_rack orange_bowl rack))
  (:goal (and
    (clean table)
    (drawer_closed yellow_drawer)
    (in_bowl corn orange_bowl)
    (inside towel yellow_drawer))))
