; learned from demo_32_rack_holds
(define (domain rack-holds)
  (:requirements :strips :typing)
  (:types
    item rack - object)
  (:predicates
    (hand_free)
    (holding ?x - item)
    (on_table ?x - item)
    (rack_holds ?x - rack ?y - item))
  (:action pick_up
    :parameters (?obj - item)
    :precondition (and (hand_free) (on_table ?obj))
    :effect (and (holding ?obj) (not (hand_free)) (not (on_table ?obj))))
  (:action put_on_rack
    :parameters (?obj - item ?rack - rack)
    :precondition (and (holding ?obj))
    :effect (and (rack_holds ?rack ?obj) (hand_free) (not (holding ?obj)))))
