; learned from demo_42_bowl_off_rack
(define (domain bowl-off-rack)
  (:requirements :strips :typing)
  (:types
    bowl - item
    item rack - object)
  (:predicates
    (hand_free)
    (holding ?x - item)
    (in_bowl ?x - item ?y - bowl)
    (on_rack ?x - item ?y - rack)
    (on_table ?x - item))
  (:action take_from_rack
    :parameters (?x - item ?y - rack)
    :precondition (and (hand_free) (on_rack ?x ?y))
    :effect (and (holding ?x) (not (hand_free)) (not (on_rack ?x ?y))))
  (:action pick_up
    :parameters (?o - item)
    :precondition (and (hand_free) (on_table ?o))
    :effect (and (holding ?o) (not (hand_free)) (not (on_table ?o))))
  (:action put_down
    :parameters (?o - item)
    :precondition (and (holding ?o))
    :effect (and (on_table ?o) (hand_free) (not (holding ?o))))
  (:action put_in_bowl
    :parameters (?o - item ?b - bowl)
    :precondition (and (holding ?o) (on_table ?b))
    :effect (and (in_bowl ?o ?b) (hand_free) (not (holding ?o)))))
