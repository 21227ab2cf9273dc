; learned from demo_05_bowl_to_table
(define (domain bowl-to-table)
  (:requirements :strips :typing)
  (:types
    bowl item - object)
  (:predicates
    (HandEmpty)
    (Holding ?x - item)
    (InBowl ?x - item ?y - bowl)
    (OnTable ?x - item))
  (:action TakeFromBowl
    :parameters (?obj - item ?bowl - bowl)
    :precondition (and (HandEmpty) (InBowl ?obj ?bowl))
    :effect (and (Holding ?obj) (not (HandEmpty)) (not (InBowl ?obj ?bowl))))
  (:action PutOnTable
    :parameters (?obj - item)
    :precondition (and (Holding ?obj))
    :effect (and (OnTable ?obj) (HandEmpty) (not (Holding ?obj)))))
