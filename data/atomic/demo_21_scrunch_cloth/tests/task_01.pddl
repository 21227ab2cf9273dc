(define (problem task-21)
  (:domain scrunch-cloth)
  (:objects
    cloth - cloth)
  (:init
    (gripper_empty)
    (spread_out cloth))
  (:goal (and (scrunched cloth))))
