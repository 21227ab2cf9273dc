(define (problem kitchen-16)
  (:domain skills)
  (:objects
    brown_bowl - bowl
    tea_towel - cloth
    mug - cup
    blue_drawer - drawer
    banana tomato - food
    red_pot_lid - lid
    red_pot - pot
    rack - rack
    table - table
    whisk - utensil)
  (:init
    (drawer_closed blue_drawer)
    (flat tea_towel)
    (hand_free)
    (in_drawer whisk blue_drawer)
    (in_pot banana red_pot)
    (lid_on red_pot_lid red_pot)
    (on_rack brown_bowl rack)
    (on_table mug table)
    (on_table tea_towel table)
    (on_table tomato table))
  (:goal (and
    (folded tea_towel)
    (in_pot tomato red_pot)
    (on_rack mug rack)
    (stirred brown_bowl))))
