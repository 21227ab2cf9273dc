(define (problem kitchen-15)
  (:domain meta)
  (:objects
    purple_bowl white_bowl - bowl
    egg salt_shaker spoon tomato - item
    brown_pot_lid - lid
    brown_pot - pot
    rack - rack
    table - surface)
  (:init
    (clean table)
    (hand_free)
    (inside_pot egg brown_pot)
    (lid_on brown_pot_lid brown_pot)
    (on_rack purple_bowl rack)
    (on_rack salt_shaker rack)
    (on_rack white_bowl rack)
    (on_table spoon)
    (on_table tomato))
  (:goal (and
    (in_bowl egg white_bowl)
    (inside_pot tomato brown_pot)
    (stirred purple_bowl))))
