(define (problem task-39)
  (:domain crumple)
  (:objects
    paper - cloth)
  (:init
    (hand_free)
    (flat paper))
  (:goal (and (crumpled paper))))
