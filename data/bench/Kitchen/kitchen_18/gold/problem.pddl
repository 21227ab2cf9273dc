(define (problem kitchen-18)
  (:domain meta)
  (:objects
    green_bowl - bowl
    rag - cloth
    purple_drawer - drawer
    banana fork glass onion whisk - item
    white_pot_lid - lid
    white_pot - pot
    rack - rack
    counter table - surface)
  (:init
    (clean table)
    (dirty counter)
    (drawer_closed purple_drawer)
    (flat rag)
    (hand_free)
    (inside rag purple_drawer)
    (lid_on white_pot_lid white_pot)
    (on_rack green_bowl rack)
    (on_table banana)
    (on_table fork)
    (on_table glass)
    (on_table onion)
    (on_table whisk))
  (:goal (and
    (clean counter)
    (drawer_closed purple_drawer)
    (inside rag purple_drawer)
    (inside_pot onion white_pot)
    (lid_on white_pot_lid white_pot)
    (on_rack glass rack)
    (stirred green_bowl))))
