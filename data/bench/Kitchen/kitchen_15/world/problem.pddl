(define (problem kitchen-15)
  (:domain skills)
  (:objects
    purple_bowl white_bowl - bowl
    egg tomato - food
    brown_pot_lid - lid
    brown_pot - pot
    rack - rack
    table - table
    salt_shaker - tool
    spoon - utensil)
  (:init
    (hand_free)
    (in_pot egg brown_pot)
    (lid_on brown_pot_lid brown_pot)
    (on_rack purple_bowl rack)
    (on_rack salt_shaker rack)
    (on_rack white_bowl rack)
    (on_table spoon table)
    (on_table tomato table))
  (:goal (and
    (in_bowl egg white_bowl)
    (in_pot tomato brown_pot)
    (stirred purple_bowl))))
