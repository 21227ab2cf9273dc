(define (problem kitchen-07)
  (:domain meta)
  (:objects
    green_bowl - bowl
    cloth - cloth
    red_drawer - drawer
    mug salt_shaker tomato - item
    red_pot_lid - lid
    red_pot - pot
    rack - rack
    counter table - surface)
  (:init
    (clean table)
    (dirty counter)
    (drawer_closed red_drawer)
    (flat cloth)
    (hand_free)
    (in_bowl salt_shaker green_bowl)
    (inside cloth red_drawer)
    (inside_pot tomato red_pot)
    (lid_on red_pot_lid red_pot)
    (on_rack green_bowl rack)
    (on_table mug))
  (:goal (and
    (clean counter)
    (in_bowl tomato green_bowl)
    (on_rack mug rack))))
