(define (problem task-41)
  (:domain uncover-pot)
  (:objects
    corn1 - item
    lid1 - lid
    pot1 - pot)
  (:init
    (hand_free)
    (in_pot corn1 pot1)
    (lid_on lid1 pot1))
  (:goal (and (holding corn1))))
