(define (problem task-13)
  (:domain cover-pot)
  (:objects
    lid - lid
    pot - pot)
  (:init
    (hand_free)
    (on_table lid))
  (:goal (and (covers lid pot))))
