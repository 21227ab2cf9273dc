(define (problem task-11)
  (:domain take-from-drawer)
  (:objects
    drawer - drawer
    scissors - item)
  (:init
    (hand_free)
    (drawer_is_shut drawer)
    (in_drawer scissors drawer))
  (:goal (and (on_table scissors))))
