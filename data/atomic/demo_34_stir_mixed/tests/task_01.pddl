(define (problem task-34)
  (:domain stir-mixed)
  (:objects
    bowl - bowl
    whisk - item)
  (:init
    (handempty)
    (ontable whisk))
  (:goal (and (is_mixed bowl))))
