; Blocks world with a single robot arm (four operators).
(define (domain blocks)
  (:requirements :strips :typing)
  (:types
    block)
  (:predicates
    (clear ?x - block)
    (handempty)
    (holding ?x - block)
    (on ?x ?y - block)
    (ontable ?x - block))
  (:action pick-up
    :parameters (?x - block)
    :precondition (and
      (clear ?x)
      (handempty)
      (ontable ?x))
    :effect (and
      (not (clear ?x))
      (not (handempty))
      (holding ?x)
      (not (ontable ?x))))
  (:action put-down
    :parameters (?x - block)
    :precondition (and
      (holding ?x))
    :effect (and
      (clear ?x)
      (handempty)
      (not (holding ?x))
      (ontable ?x)))
  (:action stack
    :parameters (?x ?y - block)
    :precondition (and
      (clear ?y)
      (holding ?x))
    :effect (and
      (clear ?x)
      (not (clear ?y))
      (handempty)
      (not (holding ?x))
      (on ?x ?y)))
  (:action unstack
    :parameters (?x ?y - block)
    :precondition (and
      (clear ?x)
      (handempty)
      (on ?x ?y))
    :effect (and
      (not (clear ?x))
      (clear ?y)
      (not (handempty))
      (holding ?x)
      (not (on ?x ?y)))))
