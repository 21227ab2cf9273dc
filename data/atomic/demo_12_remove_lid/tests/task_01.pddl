(define (problem task-12)
  (:domain remove-lid)
  (:objects
    lid1 - lid
    pot1 - pot)
  (:init
    (handempty)
    (lid_on lid1 pot1))
  (:goal (and (ontable lid1))))
