(define (problem kitchen-10)
  (:domain meta)
  (:objects
    white_bowl - bowl
    rag - cloth
    brown_drawer - drawer
    banana glass onion potato salt_shaker - item
    brown_pot_lid orange_pot_lid - lid
    brown_pot orange_pot - pot
    rack - rack
    counter table - surface)
  (:init
    (clean table)
    (dirty counter)
    (drawer_closed brown_drawer)
    (flat rag)
    (hand_free)
    (in_bowl banana white_bowl)
    (inside rag brown_drawer)
    (inside_pot onion orange_pot)
    (inside_pot salt_shaker orange_pot)
    (lid_on brown_pot_lid brown_pot)
    (lid_on orange_pot_lid orange_pot)
    (on_rack glass rack)
    (on_rack white_bowl rack)
    (on_table potato))
  (:goal (and
    (clean counter)
    (in_bowl onion white_bowl)
    (inside_pot potato brown_pot)
    (lid_on brown_pot_lid brown_pot)
    (on_table glass))))
