(define (problem task-19)
  (:domain stir-bowl)
  (:objects
    bowl - bowl
    spoon - item)
  (:init
    (hand_free)
    (on_table spoon))
  (:goal (and (stirred bowl))))
