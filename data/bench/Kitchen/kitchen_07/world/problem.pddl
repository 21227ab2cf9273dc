(define (problem kitchen-07)
  (:domain skills)
  (:objects
    green_bowl - bowl
    cloth - cloth
    mug - cup
    red_drawer - drawer
    tomato - food
    red_pot_lid - lid
    red_pot - pot
    rack - rack
    counter - surface
    table - table
    salt_shaker - tool)
  (:init
    (dirty counter)
    (drawer_closed red_drawer)
    (flat cloth)
    (hand_free)
    (in_bowl salt_shaker green_bowl)
    (in_drawer cloth red_drawer)
    (in_pot tomato red_pot)
    (lid_on red_pot_lid red_pot)
    (on_rack green_bowl rack)
    (on_table mug table))
  (:goal (and
    (clean counter)
    (in_bowl tomato green_bowl)
    (on_rack mug rack))))
