(define (problem task-29)
  (:domain stack-clear)
  (:objects
    small big - block)
  (:init
    (hand_empty)
    (on_table small)
    (on_table big)
    (is_clear small)
    (is_clear big))
  (:goal (and (below big small))))
