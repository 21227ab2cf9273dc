(define (problem kitchen-12)
  (:domain meta)
  (:objects
    pink_bowl - bowl
    banana corn glass mug onion - item
    pink_pot_lid - lid
    pink_pot - pot
    rack - rack
    table - surface)
  (:init
    (clean table)
    (hand_free)
    (inside_pot corn pink_pot)
    (inside_pot mug pink_pot)
    (lid_on pink_pot_lid pink_pot)
    (on_rack banana rack)
    (on_rack glass rack)
    (on_rack pink_bowl rack)
    (on_table onion))
  (:goal (and
    (in_bowl corn pink_bowl)
    (inside_pot onion pink_pot)
    (lid_on pink_pot_lid pink_pot)
    (on_table glass))))
