(define (problem task-15)
  (:domain unstack-blocks)
  (:objects
    green yellow - block)
  (:init
    (hand_free)
    (on_top_of green yellow)
    (on_table yellow)
    (is_clear green))
  (:goal (and (on_table green) (is_clear yellow))))
