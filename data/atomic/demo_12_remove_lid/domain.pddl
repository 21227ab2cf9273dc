; learned from demo_12_remove_lid
(define (domain remove-lid)
  (:requirements :strips :typing)
  (:types
    lid - item
    item pot - object)
  (:predicates
    (handempty)
    (holding ?x - item)
    (lid_on ?x - lid ?y - pot)
    (ontable ?x - item))
  (:action remove_lid
    :parameters (?lid - lid ?pot - pot)
    :precondition (and (handempty) (lid_on ?lid ?pot))
    :effect (and (holding ?lid) (not (handempty)) (not (lid_on ?lid ?pot))))
  (:action put_down
    :parameters (?obj - item)
    :precondition (and (holding ?obj))
    :effect (and (ontable ?obj) (handempty) (not (holding ?obj)))))
