; learned from demo_31_wipe_stained
(define (domain wipe-stained)
  (:requirements :strips :typing)
  (:types
    cloth - item
    item surface - object)
  (:predicates
    (hand_free)
    (holding ?x - item)
    (on_table ?x - item)
    (stained ?x - surface)
    (wiped ?x - surface))
  (:action pick_up
    :parameters (?x - item)
    :precondition (and (hand_free) (on_table ?x))
    :effect (and (holding ?x) (not (hand_free)) (not (on_table ?x))))
  (:action wipe_table
    :parameters (?x - cloth ?y - surface)
    :precondition (and (holding ?x) (stained ?y))
    :effect (and (wiped ?y) (not (stained ?y)))))
