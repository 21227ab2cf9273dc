(define (problem task-20)
  (:domain fold-cloth)
  (:objects
    towel - cloth)
  (:init
    (hand_free)
    (flat towel))
  (:goal (and (folded towel))))
