; learned from demo_37_drawer_put_away
(define (domain drawer-put-away)
  (:requirements :strips :typing)
  (:types
    drawer item - object)
  (:predicates
    (hand_free)
    (holding ?x - item)
    (in_drawer ?x - item ?y - drawer)
    (is_closed ?x - drawer)
    (is_open ?x - drawer)
    (on_table ?x - item))
  (:action open_drawer
    :parameters (?d - drawer)
    :precondition (and (hand_free) (is_closed ?d))
    :effect (and (is_open ?d) (not (is_closed ?d))))
  (:action pick_up
    :parameters (?o - item)
    :precondition (and (hand_free) (on_table ?o))
    :effect (and (holding ?o) (not (hand_free)) (not (on_table ?o))))
  (:action put_in_drawer
    :parameters (?o - item ?d - drawer)
    :precondition (and (holding ?o) (is_open ?d))
    :effect (and (in_drawer ?o ?d) (hand_free) (not (holding ?o)))))
