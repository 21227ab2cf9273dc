(define (problem kitchen-25)
  (:domain meta)
  (:objects
    white_bowl - bowl
    sponge - cloth
    cutlery_drawer - drawer
    carrot corn knife milk_cup potato spoon - item
    small_lid soup_lid - lid
    small_pot soup_pot - pot
    rack - rack
    counter table - surface)
  (:init
    (clean table)
    (dirty counter)
    (drawer_closed cutlery_drawer)
    (flat sponge)
    (full milk_cup)
    (hand_free)
    (inside sponge cutlery_drawer)
    (inside spoon cutlery_drawer)
    (inside_pot corn small_pot)
    (lid_on small_lid small_pot)
    (lid_on soup_lid soup_pot)
    (on_rack milk_cup rack)
    (on_rack white_bowl rack)
    (on_table carrot)
    (on_table knife)
    (on_table potato))
  (:goal (and
    (clean counter)
    (drawer_closed cutlery_drawer)
    (full white_bowl)
    (in_bowl corn white_bowl)
    (inside spoon cutlery_drawer)
    (inside_pot carrot soup_pot)
    (inside_pot potato soup_pot)
    (lid_on soup_lid soup_pot)
    (on_rack milk_cup rack)
    (stirred white_bowl))))
