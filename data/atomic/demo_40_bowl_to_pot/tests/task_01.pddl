(define (problem task-40)
  (:domain bowl-to-pot)
  (:objects
    bowl - bowl
    egg - item
    pot - pot)
  (:init
    (hand_free)
    (in_bowl egg bowl))
  (:goal (and (in_pot egg pot))))
