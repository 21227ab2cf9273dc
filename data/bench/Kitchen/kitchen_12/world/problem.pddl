(define (problem kitchen-12)
  (:domain skills)
  (:objects
    pink_bowl - bowl
    glass mug - cup
    banana corn onion - food
    pink_pot_lid - lid
    pink_pot - pot
    rack - rack
    table - table)
  (:init
    (hand_free)
    (in_pot corn pink_pot)
    (in_pot mug pink_pot)
    (lid_on pink_pot_lid pink_pot)
    (on_rack banana rack)
    (on_rack glass rack)
    (on_rack pink_bowl rack)
    (on_table onion table))
  (:goal (and
    (in_bowl corn pink_bowl)
    (in_pot onion pink_pot)
    (lid_on pink_pot_lid pink_pot)
    (on_table glass table))))
