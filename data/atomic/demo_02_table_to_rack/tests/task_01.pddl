(define (problem task-02)
  (:domain table-to-rack)
  (:objects
    mug - item
    rack1 - rack)
  (:init
    (handempty)
    (ontable mug))
  (:goal (and (on_rack mug rack1))))
