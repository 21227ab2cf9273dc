(define (problem kitchen-21)
  (:domain skills)
  (:objects
    white_bowl - bowl
    tissue - cloth
    water_cup - cup
    onion potato - food
    pink_pot_lid - lid
    pink_pot - pot
    rack - rack
    table - table
    knife - tool)
  (:init
    (flat tissue)
    (full water_cup)
    (hand_free)
    (in_pot onion pink_pot)
    (lid_on pink_pot_lid pink_pot)
    (on_rack knife rack)
    (on_rack water_cup rack)
    (on_rack white_bowl rack)
    (on_table potato table)
    (on_table tissue table))
  (:goal (and
    (filled white_bowl)
    (folded tissue)
    (in_bowl onion white_bowl)
    (in_pot potato pink_pot))))
