; learned from demo_28_drawer_open_closed
(define (domain drawer-open-closed)
  (:requirements :strips :typing)
  (:types
    drawer - object)
  (:predicates
    (HandFree)
    (IsClosed ?x - drawer)
    (IsOpen ?x - drawer))
  (:action OpenDrawer
    :parameters (?drawer - drawer)
    :precondition (and (HandFree) (IsClosed ?drawer))
    :effect (and (IsOpen ?drawer) (not (IsClosed ?drawer)))))
