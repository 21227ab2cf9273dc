(define (problem kitchen-22)
  (:domain meta)
  (:objects
    purple_bowl - bowl
    sponge tea_towel - cloth
    red_drawer - drawer
    apple knife onion water_cup - item
    brown_pot_lid - lid
    brown_pot - pot
    rack - rack
    counter table - surface)
  (:init
    (clean table)
    (dirty counter)
    (drawer_closed red_drawer)
    (flat sponge)
    (flat tea_towel)
    (full water_cup)
    (hand_free)
    (in_bowl apple purple_bowl)
    (inside sponge red_drawer)
    (inside_pot onion brown_pot)
    (lid_on brown_pot_lid brown_pot)
    (on_rack purple_bowl rack)
    (on_rack water_cup rack)
    (on_table knife)
    (on_table tea_towel))
  (:goal (and
    (clean counter)
    (drawer_closed red_drawer)
    (full purple_bowl)
    (in_bowl onion purple_bowl)
    (inside sponge red_drawer)
    (scrunched tea_towel))))
