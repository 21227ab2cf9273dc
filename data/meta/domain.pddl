(define (domain meta)
  (:requirements :strips :typing)
  (:types
    block cloth lid - item
    bowl drawer item pot rack spot surface)
  (:predicates
    (at ?x - item ?y - spot)
    (clean ?x - surface)
    (dirty ?x - surface)
    (drawer_closed ?x - drawer)
    (drawer_open ?x - drawer)
    (flat ?x - cloth)
    (folded ?x - cloth)
    (full ?x)
    (hand_free)
    (holding ?x - item)
    (in_bowl ?x - item ?y - bowl)
    (inside ?x - item ?y - drawer)
    (inside_pot ?x - item ?y - pot)
    (is_clear ?x - block)
    (lid_on ?x - lid ?y - pot)
    (on_rack ?x - item ?y - rack)
    (on_table ?x - item)
    (on_top_of ?x ?y - block)
    (rack_holds ?x - rack ?y - item)
    (scrunched ?x - cloth)
    (stirred ?x - bowl))
  (:action close_drawer
    :parameters (?drawer - drawer)
    :precondition (and
      (drawer_open ?drawer)
      (hand_free))
    :effect (and
      (drawer_closed ?drawer)
      (not (drawer_open ?drawer))))
  (:action drop_in_pot
    :parameters (?item - item ?container - pot)
    :precondition (and
      (holding ?item))
    :effect (and
      (hand_free)
      (not (holding ?item))
      (inside_pot ?item ?container)))
  (:action fold
    :parameters (?c - cloth)
    :precondition (and
      (flat ?c)
      (hand_free))
    :effect (and
      (not (flat ?c))
      (folded ?c)))
  (:action open
    :parameters (?d - drawer)
    :precondition (and
      (drawer_closed ?d)
      (hand_free))
    :effect (and
      (not (drawer_closed ?d))
      (drawer_open ?d)))
  (:action pick_from_drawer
    :parameters (?o - item ?d - drawer)
    :precondition (and
      (drawer_open ?d)
      (hand_free)
      (inside ?o ?d))
    :effect (and
      (not (hand_free))
      (holding ?o)
      (not (inside ?o ?d))))
  (:action pick_up
    :parameters (?o - item)
    :precondition (and
      (hand_free)
      (on_table ?o))
    :effect (and
      (not (hand_free))
      (holding ?o)
      (not (on_table ?o))))
  (:action pickup
    :parameters (?top - block)
    :precondition (and
      (hand_free)
      (is_clear ?top)
      (on_table ?top))
    :effect (and
      (not (hand_free))
      (holding ?top)
      (not (is_clear ?top))
      (not (on_table ?top))))
  (:action place_on_rack
    :parameters (?obj - item ?rack - rack)
    :precondition (and
      (holding ?obj))
    :effect (and
      (hand_free)
      (not (holding ?obj))
      (on_rack ?obj ?rack)))
  (:action pour
    :parameters (?c - item ?b - bowl)
    :precondition (and
      (full ?c)
      (holding ?c))
    :effect (and
      (full ?b)
      (not (full ?c))))
  (:action push
    :parameters (?o - item ?from ?to - spot)
    :precondition (and
      (at ?o ?from)
      (hand_free))
    :effect (and
      (not (at ?o ?from))
      (at ?o ?to)))
  (:action put_down
    :parameters (?o - item)
    :precondition (and
      (holding ?o))
    :effect (and
      (hand_free)
      (not (holding ?o))
      (on_table ?o)))
  (:action put_down_block
    :parameters (?top - block)
    :precondition (and
      (holding ?top))
    :effect (and
      (hand_free)
      (not (holding ?top))
      (is_clear ?top)
      (on_table ?top)))
  (:action put_in_bowl
    :parameters (?o - item ?b - bowl)
    :precondition (and
      (holding ?o))
    :effect (and
      (hand_free)
      (not (holding ?o))
      (in_bowl ?o ?b)))
  (:action put_inside
    :parameters (?x - item ?y - drawer)
    :precondition (and
      (drawer_open ?y)
      (holding ?x))
    :effect (and
      (hand_free)
      (not (holding ?x))
      (inside ?x ?y)))
  (:action put_lid_on
    :parameters (?l - lid ?p - pot)
    :precondition (and
      (holding ?l))
    :effect (and
      (hand_free)
      (not (holding ?l))
      (lid_on ?l ?p)))
  (:action put_on_rack
    :parameters (?obj - item ?rack - rack)
    :precondition (and
      (holding ?obj))
    :effect (and
      (hand_free)
      (not (holding ?obj))
      (rack_holds ?rack ?obj)))
  (:action remove_lid
    :parameters (?lid - lid ?pot - pot)
    :precondition (and
      (hand_free)
      (lid_on ?lid ?pot))
    :effect (and
      (not (hand_free))
      (holding ?lid)
      (not (lid_on ?lid ?pot))))
  (:action scrunch
    :parameters (?cloth - cloth)
    :precondition (and
      (flat ?cloth)
      (hand_free))
    :effect (and
      (not (flat ?cloth))
      (scrunched ?cloth)))
  (:action stack
    :parameters (?top ?bottom - block)
    :precondition (and
      (holding ?top)
      (is_clear ?bottom))
    :effect (and
      (hand_free)
      (not (holding ?top))
      (not (is_clear ?bottom))
      (is_clear ?top)
      (on_top_of ?top ?bottom)))
  (:action stir
    :parameters (?u - item ?b - bowl)
    :precondition (and
      (holding ?u))
    :effect (and
      (stirred ?b)))
  (:action take_from_rack
    :parameters (?x - item ?y - rack)
    :precondition (and
      (hand_free)
      (on_rack ?x ?y))
    :effect (and
      (not (hand_free))
      (holding ?x)
      (not (on_rack ?x ?y))))
  (:action take_out_of_pot
    :parameters (?o - item ?p - pot)
    :precondition (and
      (hand_free)
      (inside_pot ?o ?p))
    :effect (and
      (not (hand_free))
      (holding ?o)
      (not (inside_pot ?o ?p))))
  (:action takefrombowl
    :parameters (?obj - item ?bowl - bowl)
    :precondition (and
      (hand_free)
      (in_bowl ?obj ?bowl))
    :effect (and
      (not (hand_free))
      (holding ?obj)
      (not (in_bowl ?obj ?bowl))))
  (:action unstack
    :parameters (?top ?bottom - block)
    :precondition (and
      (hand_free)
      (is_clear ?top)
      (on_top_of ?top ?bottom))
    :effect (and
      (not (hand_free))
      (holding ?top)
      (is_clear ?bottom)
      (not (is_clear ?top))
      (not (on_top_of ?top ?bottom))))
  (:action wipe_surface
    :parameters (?c - cloth ?s - surface)
    :precondition (and
      (dirty ?s)
      (holding ?c))
    :effect (and
      (clean ?s)
      (not (dirty ?s)))))
