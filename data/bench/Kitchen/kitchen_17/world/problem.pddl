(define (problem kitchen-17)
  (:domain skills)
  (:objects
    orange_bowl - bowl
    napkin - cloth
    rack - rack
    table - table
    fork plate - tool
    whisk - utensil)
  (:init
    (flat napkin)
    (hand_free)
    (on_rack fork rack)
    (on_rack orange_bowl rack)
    (on_rack plate rack)
    (on_table napkin table)
    (on_table whisk table))
  (:goal (and
    (on_table plate table)
    (scrunched napkin)
    (stirred orange_bowl))))
