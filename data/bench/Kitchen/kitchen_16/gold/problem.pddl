(define (problem kitchen-16)
  (:domain meta)
  (:objects
    brown_bowl - bowl
    tea_towel - cloth
    blue_drawer - drawer
    banana mug tomato whisk - item
    red_pot_lid - lid
    red_pot - pot
    rack - rack
    table - surface)
  (:init
    (clean table)
    (drawer_closed blue_drawer)
    (flat tea_towel)
    (hand_free)
    (inside whisk blue_drawer)
    (inside_pot banana red_pot)
    (lid_on red_pot_lid red_pot)
    (on_rack brown_bowl rack)
    (on_table mug)
    (on_table tea_towel)
    (on_table tomato))
  (:goal (and
    (folded tea_towel)
    (inside_pot tomato red_pot)
    (on_rack mug rack)
    (stirred brown_bowl))))
