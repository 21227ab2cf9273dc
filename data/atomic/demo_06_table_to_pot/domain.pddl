; learned from demo_06_table_to_pot
(define (domain table-to-pot)
  (:requirements :strips :typing)
  (:types
    item pot - object)
  (:predicates
    (arm_empty)
    (inside_pot ?x - item ?y - pot)
    (is_on_table ?x - item)
    (robot_holding ?x - item))
  (:action grasp_from_table
    :parameters (?item - item)
    :precondition (and (arm_empty) (is_on_table ?item))
    :effect (and (robot_holding ?item) (not (arm_empty)) (not (is_on_table ?item))))
  (:action drop_in_pot
    :parameters (?item - item ?container - pot)
    :precondition (and (robot_holding ?item))
    :effect (and (inside_pot ?item ?container) (arm_empty) (not (robot_holding ?item)))))
