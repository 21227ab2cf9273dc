; learned from demo_09_close_drawer
(define (domain close-drawer)
  (:requirements :strips :typing)
  (:types
    drawer - object)
  (:predicates
    (drawer_closed ?x - drawer)
    (drawer_open ?x - drawer)
    (handempty))
  (:action close_drawer
    :parameters (?drawer - drawer)
    :precondition (and (handempty) (drawer_open ?drawer))
    :effect (and (drawer_closed ?drawer) (not (drawer_open ?drawer)))))
