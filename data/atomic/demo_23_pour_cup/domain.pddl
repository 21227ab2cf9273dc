; learned from demo_23_pour_cup
(define (domain pour-cup)
  (:requirements :strips :typing)
  (:types
    bowl item - object)
  (:predicates
    (full ?x - object)
    (hand_free)
    (holding ?x - item)
    (on_table ?x - item))
  (:action pick_up
    :parameters (?o - item)
    :precondition (and (hand_free) (on_table ?o))
    :effect (and (holding ?o) (not (hand_free)) (not (on_table ?o))))
  (:action pour
    :parameters (?c - item ?b - bowl)
    :precondition (and (holding ?c) (full ?c))
    :effect (and (full ?b) (not (full ?c)))))
