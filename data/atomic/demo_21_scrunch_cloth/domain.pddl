; learned from demo_21_scrunch_cloth
(define (domain scrunch-cloth)
  (:requirements :strips :typing)
  (:types
    cloth - item
    item - object)
  (:predicates
    (gripper_empty)
    (scrunched ?x - cloth)
    (spread_out ?x - cloth))
  (:action scrunch
    :parameters (?cloth - cloth)
    :precondition (and (gripper_empty) (spread_out ?cloth))
    :effect (and (scrunched ?cloth) (not (spread_out ?cloth)))))
