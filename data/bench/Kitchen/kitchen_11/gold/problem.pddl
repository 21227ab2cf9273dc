(define (problem kitchen-11)
  (:domain meta)
  (:objects
    brown_bowl - bowl
    tissue - cloth
    apple glass knife spatula - item
    rack - rack
    table - surface)
  (:init
    (clean table)
    (flat tissue)
    (hand_free)
    (in_bowl apple brown_bowl)
    (on_rack brown_bowl rack)
    (on_rack glass rack)
    (on_rack knife rack)
    (on_table spatula)
    (on_table tissue))
  (:goal (and
    (folded tissue)
    (on_table glass)
    (stirred brown_bowl))))
