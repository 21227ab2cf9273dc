(define (problem task-38)
  (:domain camel-pick)
  (:objects
    orange - item)
  (:init
    (HandFree)
    (OnTable orange))
  (:goal (and (Holding orange))))
