(define (problem task-04)
  (:domain table-to-bowl)
  (:objects
    bowl1 - bowl
    strawberry - item)
  (:init
    (hand_free)
    (on_table strawberry))
  (:goal (and (in_bowl strawberry bowl1))))
