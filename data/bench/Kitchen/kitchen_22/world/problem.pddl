(define (problem kitchen-22)
  (:domain skills)
  (:objects
    purple_bowl - bowl
    sponge tea_towel - cloth
    water_cup - cup
    red_drawer - drawer
    apple onion - food
    brown_pot_lid - lid
    brown_pot - pot
    rack - rack
    counter - surface
    table - table
    knife - tool)
  (:init
    (dirty counter)
    (drawer_closed red_drawer)
    (flat sponge)
    (flat tea_towel)
    (full water_cup)
    (hand_free)
    (in_bowl apple purple_bowl)
    (in_drawer sponge red_drawer)
    (in_pot onion brown_pot)
    (lid_on brown_pot_lid brown_pot)
    (on_rack purple_bowl rack)
    (on_rack water_cup rack)
    (on_table knife table)
    (on_table tea_towel table))
  (:goal (and
    (clean counter)
    (drawer_closed red_drawer)
    (filled purple_bowl)
    (in_bowl onion purple_bowl)
    (in_drawer sponge red_drawer)
    (scrunched tea_towel))))
