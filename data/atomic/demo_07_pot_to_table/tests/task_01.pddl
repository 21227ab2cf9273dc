(define (problem task-07)
  (:domain pot-to-table)
  (:objects
    potato - item
    pot - pot)
  (:init
    (hand_free)
    (in_pot potato pot))
  (:goal (and (on_table potato))))
