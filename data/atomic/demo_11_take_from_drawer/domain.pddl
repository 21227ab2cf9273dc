; learned from demo_11_take_from_drawer
(define (domain take-from-drawer)
  (:requirements :strips :typing)
  (:types
    drawer item - object)
  (:predicates
    (drawer_is_open ?x - drawer)
    (drawer_is_shut ?x - drawer)
    (hand_free)
    (holding ?x - item)
    (in_drawer ?x - item ?y - drawer)
    (on_table ?x - item))
  (:action pull_open_drawer
    :parameters (?d - drawer)
    :precondition (and (hand_free) (drawer_is_shut ?d))
    :effect (and (drawer_is_open ?d) (not (drawer_is_shut ?d))))
  (:action pick_from_drawer
    :parameters (?o - item ?d - drawer)
    :precondition (and (hand_free) (drawer_is_open ?d) (in_drawer ?o ?d))
    :effect (and (holding ?o) (not (hand_free)) (not (in_drawer ?o ?d))))
  (:action place_on_table
    :parameters (?o - item)
    :precondition (and (holding ?o))
    :effect (and (on_table ?o) (hand_free) (not (holding ?o)))))
