(define (problem task-30)
  (:domain fold-flat)
  (:objects
    napkin - cloth)
  (:init
    (handempty)
    (unfolded napkin))
  (:goal (and (is_folded napkin))))
