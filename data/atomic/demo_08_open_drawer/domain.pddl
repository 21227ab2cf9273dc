; learned from demo_08_open_drawer
(define (domain open-drawer)
  (:requirements :strips :typing)
  (:types
    drawer - object)
  (:predicates
    (hand_free)
    (is_closed ?x - drawer)
    (is_open ?x - drawer))
  (:action open_drawer
    :parameters (?d - drawer)
    :precondition (and (hand_free) (is_closed ?d))
    :effect (and (is_open ?d) (not (is_closed ?d)))))
