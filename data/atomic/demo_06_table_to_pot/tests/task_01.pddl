(define (problem task-06)
  (:domain table-to-pot)
  (:objects
    carrot - item
    pot1 - pot)
  (:init
    (arm_empty)
    (is_on_table carrot))
  (:goal (and (inside_pot carrot pot1))))
