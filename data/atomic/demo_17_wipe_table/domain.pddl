; learned from demo_17_wipe_table
(define (domain wipe-table)
  (:requirements :strips :typing)
  (:types
    cloth - item
    item surface - object)
  (:predicates
    (clean ?x - surface)
    (dirty ?x - surface)
    (hand_free)
    (holding ?x - item)
    (on_table ?x - item))
  (:action pick_up
    :parameters (?o - item)
    :precondition (and (hand_free) (on_table ?o))
    :effect (and (holding ?o) (not (hand_free)) (not (on_table ?o))))
  (:action wipe_surface
    :parameters (?c - cloth ?s - surface)
    :precondition (and (holding ?c) (dirty ?s))
    :effect (and (clean ?s) (not (dirty ?s)))))
