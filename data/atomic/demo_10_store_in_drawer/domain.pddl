; learned from demo_10_store_in_drawer
(define (domain store-in-drawer)
  (:requirements :strips :typing)
  (:types
    drawer item - object)
  (:predicates
    (closed ?x - drawer)
    (grasped ?x - item)
    (gripper_empty)
    (inside ?x - item ?y - drawer)
    (ontable ?x - item)
    (opened ?x - drawer))
  (:action open
    :parameters (?y - drawer)
    :precondition (and (gripper_empty) (closed ?y))
    :effect (and (opened ?y) (not (closed ?y))))
  (:action grasp
    :parameters (?x - item)
    :precondition (and (gripper_empty) (ontable ?x))
    :effect (and (grasped ?x) (not (gripper_empty)) (not (ontable ?x))))
  (:action put_inside
    :parameters (?x - item ?y - drawer)
    :precondition (and (grasped ?x) (opened ?y))
    :effect (and (inside ?x ?y) (gripper_empty) (not (grasped ?x))))
  (:action close
    :parameters (?y - drawer)
    :precondition (and (gripper_empty) (opened ?y))
    :effect (and (closed ?y) (not (opened ?y)))))
