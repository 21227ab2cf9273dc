(define (problem kitchen-10)
  (:domain skills)
  (:objects
    white_bowl - bowl
    rag - cloth
    glass - cup
    brown_drawer - drawer
    banana onion potato - food
    brown_pot_lid orange_pot_lid - lid
    brown_pot orange_pot - pot
    rack - rack
    counter - surface
    table - table
    salt_shaker - tool)
  (:init
    (dirty counter)
    (drawer_closed brown_drawer)
    (flat rag)
    (hand_free)
    (in_bowl banana white_bowl)
    (in_drawer rag brown_drawer)
    (in_pot onion orange_pot)
    (in_pot salt_shaker orange_pot)
    (lid_on brown_pot_lid brown_pot)
    (lid_on orange_pot_lid orange_pot)
    (on_rack glass rack)
    (on_rack white_bowl rack)
    (on_table potato table))
  (:goal (and
    (clean counter)
    (in_bowl onion white_bowl)
    (in_pot potato brown_pot)
    (lid_on brown_pot_lid brown_pot)
    (on_table glass table))))
