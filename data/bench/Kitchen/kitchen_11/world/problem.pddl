(define (problem kitchen-11)
  (:domain skills)
  (:objects
    brown_bowl - bowl
    tissue - cloth
    glass - cup
    apple - food
    rack - rack
    table - table
    knife - tool
    spatula - utensil)
  (:init
    (flat tissue)
    (hand_free)
    (in_bowl apple brown_bowl)
    (on_rack brown_bowl rack)
    (on_rack glass rack)
    (on_rack knife rack)
    (on_table spatula table)
    (on_table tissue table))
  (:goal (and
    (folded tissue)
    (on_table glass table)
    (stirred brown_bowl))))
