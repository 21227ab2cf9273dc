(define (problem kitchen-18)
  (:domain skills)
  (:objects
    green_bowl - bowl
    rag - cloth
    glass - cup
    purple_drawer - drawer
    banana onion - food
    white_pot_lid - lid
    white_pot - pot
    rack - rack
    counter - surface
    table - table
    fork - tool
    whisk - utensil)
  (:init
    (dirty counter)
    (drawer_closed purple_drawer)
    (flat rag)
    (hand_free)
    (in_drawer rag purple_drawer)
    (lid_on white_pot_lid white_pot)
    (on_rack green_bowl rack)
    (on_table banana table)
    (on_table fork table)
    (on_table glass table)
    (on_table onion table)
    (on_table whisk table))
  (:goal (and
    (clean counter)
    (drawer_closed purple_drawer)
    (in_drawer rag purple_drawer)
    (in_pot onion white_pot)
    (lid_on white_pot_lid white_pot)
    (on_rack glass rack)
    (stirred green_bowl))))
