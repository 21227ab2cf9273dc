; An LLM-written domain with one missing ')' at the end of a precondition.
(define (domain drawer)
  (:requirements :strips :typing :negative-preconditions)
  (:types robot drawer)
  (:predicates
    (hand_free ?r - robot)
    (is_open ?d - drawer))

  (:action open_drawer
    :parameters (?r - robot ?d - drawer)
    :precondition (and (hand_free ?r)
                       (not (is_open ?d))
    :effect (is_open ?d))

  (:action close_drawer
    :parameters (?r - robot ?d - drawer)
    :precondition (and (hand_free ?r) (is_open ?d))
    :effect (not (is_open ?d))))
