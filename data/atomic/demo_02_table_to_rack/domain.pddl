; learned from demo_02_table_to_rack
(define (domain table-to-rack)
  (:requirements :strips :typing)
  (:types
    item rack - object)
  (:predicates
    (grasping ?x - item)
    (handempty)
    (on_rack ?x - item ?y - rack)
    (ontable ?x - item))
  (:action pickup
    :parameters (?obj - item)
    :precondition (and (handempty) (ontable ?obj))
    :effect (and (grasping ?obj) (not (handempty)) (not (ontable ?obj))))
  (:action place_on_rack
    :parameters (?obj - item ?rack - rack)
    :precondition (and (grasping ?obj))
    :effect (and (on_rack ?obj ?rack) (handempty) (not (grasping ?obj)))))
