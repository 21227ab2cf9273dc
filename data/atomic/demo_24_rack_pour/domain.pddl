; learned from demo_24_rack_pour
(define (domain rack-pour)
  (:requirements :strips :typing)
  (:types
    bowl item rack - object)
  (:predicates
    (grasping ?x - item)
    (handempty)
    (is_full ?x - object)
    (on_rack ?x - item ?y - rack))
  (:action pick_from_rack
    :parameters (?obj - item ?rack - rack)
    :precondition (and (handempty) (on_rack ?obj ?rack))
    :effect (and (grasping ?obj) (not (handempty)) (not (on_rack ?obj ?rack))))
  (:action pour_into
    :parameters (?cloth - item ?bowl - bowl)
    :precondition (and (grasping ?cloth) (is_full ?cloth))
    :effect (and (is_full ?bowl) (not (is_full ?cloth)))))
