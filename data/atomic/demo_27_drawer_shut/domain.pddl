; learned from demo_27_drawer_shut
(define (domain drawer-shut)
  (:requirements :strips :typing)
  (:types
    drawer - object)
  (:predicates
    (hand_free)
    (opened ?x - drawer)
    (shut ?x - drawer))
  (:action open_drawer
    :parameters (?dr - drawer)
    :precondition (and (hand_free) (shut ?dr))
    :effect (and (opened ?dr) (not (shut ?dr))))
  (:action shut_drawer
    :parameters (?dr - drawer)
    :precondition (and (hand_free) (opened ?dr))
    :effect (and (shut ?dr) (not (opened ?dr)))))
