; learned from demo_18_wipe_counter
(define (domain wipe-counter)
  (:requirements :strips :typing)
  (:types
    cloth - item
    item surface - object)
  (:predicates
    (handempty)
    (in_hand ?x - item)
    (is_clean ?x - surface)
    (is_dirty ?x - surface)
    (ontable ?x - item))
  (:action grab
    :parameters (?obj - item)
    :precondition (and (handempty) (ontable ?obj))
    :effect (and (in_hand ?obj) (not (handempty)) (not (ontable ?obj))))
  (:action wipe
    :parameters (?cloth - cloth ?surf - surface)
    :precondition (and (in_hand ?cloth) (is_dirty ?surf))
    :effect (and (is_clean ?surf) (not (is_dirty ?surf)))))
