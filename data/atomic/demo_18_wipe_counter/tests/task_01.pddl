(define (problem task-18)
  (:domain wipe-counter)
  (:objects
    towel - cloth
    counter - surface)
  (:init
    (handempty)
    (ontable towel)
    (is_dirty counter))
  (:goal (and (is_clean counter))))
