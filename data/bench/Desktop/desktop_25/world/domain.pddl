(define (domain skills)
  (:requirements :strips :typing)
  (:types
    lid thing - graspable
    book cloth cup document food tool utensil - item
    table - surface
    block item - thing
    appliance bowl box button drawer graspable pot rack spot support surface)
  (:predicates
    (at ?x - box ?s - spot)
    (clean ?s - surface)
    (clear ?b - block)
    (controls ?b - button ?a - appliance)
    (dirty ?s - surface)
    (drawer_closed ?d - drawer)
    (drawer_open ?d - drawer)
    (filled ?b - bowl)
    (flat ?c - cloth)
    (folded ?c - cloth)
    (full ?c - cup)
    (hand_free)
    (has_switch ?a - appliance)
    (holding ?o - graspable)
    (in_bowl ?o - graspable ?b - bowl)
    (in_drawer ?o - graspable ?d - drawer)
    (in_pot ?o - graspable ?p - pot)
    (leaning ?o - book ?w - support)
    (lid_on ?l - lid ?p - pot)
    (on_block ?a ?b - block)
    (on_rack ?o - graspable ?r - rack)
    (on_table ?o - graspable ?t - table)
    (scrunched ?c - cloth)
    (stirred ?b - bowl)
    (switched_off ?a - appliance)
    (switched_on ?a - appliance)
    (uncovered ?p - pot))
  (:action close_drawer
    :parameters (?d - drawer)
    :precondition (and
      (drawer_open ?d)
      (hand_free))
    :effect (and
      (drawer_closed ?d)
      (not (drawer_open ?d))))
  (:action fold_cloth
    :parameters (?c - cloth ?t - table)
    :precondition (and
      (flat ?c)
      (hand_free)
      (on_table ?c ?t))
    :effect (and
      (not (flat ?c))
      (folded ?c)))
  (:action lean_book
    :parameters (?o - book ?w - support)
    :precondition (and
      (holding ?o))
    :effect (and
      (hand_free)
      (not (holding ?o))
      (leaning ?o ?w)))
  (:action open_drawer
    :parameters (?d - drawer)
    :precondition (and
      (drawer_closed ?d)
      (hand_free))
    :effect (and
      (not (drawer_closed ?d))
      (drawer_open ?d)))
  (:action pick_block_from_table
    :parameters (?b - block ?t - table)
    :precondition (and
      (clear ?b)
      (hand_free)
      (on_table ?b ?t))
    :effect (and
      (not (clear ?b))
      (not (hand_free))
      (holding ?b)
      (not (on_table ?b ?t))))
  (:action pick_from_bowl
    :parameters (?o - thing ?b - bowl)
    :precondition (and
      (hand_free)
      (in_bowl ?o ?b))
    :effect (and
      (not (hand_free))
      (holding ?o)
      (not (in_bowl ?o ?b))))
  (:action pick_from_drawer
    :parameters (?o - thing ?d - drawer)
    :precondition (and
      (drawer_open ?d)
      (hand_free)
      (in_drawer ?o ?d))
    :effect (and
      (not (hand_free))
      (holding ?o)
      (not (in_drawer ?o ?d))))
  (:action pick_from_pot
    :parameters (?o - thing ?p - pot)
    :precondition (and
      (hand_free)
      (in_pot ?o ?p)
      (uncovered ?p))
    :effect (and
      (not (hand_free))
      (holding ?o)
      (not (in_pot ?o ?p))))
  (:action pick_from_rack
    :parameters (?o - thing ?r - rack)
    :precondition (and
      (hand_free)
      (on_rack ?o ?r))
    :effect (and
      (not (hand_free))
      (holding ?o)
      (not (on_rack ?o ?r))))
  (:action pick_from_table
    :parameters (?o - item ?t - table)
    :precondition (and
      (hand_free)
      (on_table ?o ?t))
    :effect (and
      (not (hand_free))
      (holding ?o)
      (not (on_table ?o ?t))))
  (:action pick_lid_from_table
    :parameters (?l - lid ?t - table)
    :precondition (and
      (hand_free)
      (on_table ?l ?t))
    :effect (and
      (not (hand_free))
      (holding ?l)
      (not (on_table ?l ?t))))
  (:action pour_into_bowl
    :parameters (?c - cup ?b - bowl)
    :precondition (and
      (full ?c)
      (holding ?c))
    :effect (and
      (filled ?b)
      (not (full ?c))))
  (:action press_button
    :parameters (?b - button ?a - appliance)
    :precondition (and
      (controls ?b ?a)
      (hand_free)
      (switched_off ?a))
    :effect (and
      (not (switched_off ?a))
      (switched_on ?a)))
  (:action pull_box
    :parameters (?x - box ?from ?to - spot)
    :precondition (and
      (at ?x ?from)
      (hand_free))
    :effect (and
      (not (at ?x ?from))
      (at ?x ?to)))
  (:action push_box
    :parameters (?x - box ?from ?to - spot)
    :precondition (and
      (at ?x ?from)
      (hand_free))
    :effect (and
      (not (at ?x ?from))
      (at ?x ?to)))
  (:action put_block_on_table
    :parameters (?b - block ?t - table)
    :precondition (and
      (holding ?b))
    :effect (and
      (clear ?b)
      (hand_free)
      (not (holding ?b))
      (on_table ?b ?t)))
  (:action put_in_bowl
    :parameters (?o - thing ?b - bowl)
    :precondition (and
      (holding ?o))
    :effect (and
      (hand_free)
      (not (holding ?o))
      (in_bowl ?o ?b)))
  (:action put_in_drawer
    :parameters (?o - thing ?d - drawer)
    :precondition (and
      (drawer_open ?d)
      (holding ?o))
    :effect (and
      (hand_free)
      (not (holding ?o))
      (in_drawer ?o ?d)))
  (:action put_in_pot
    :parameters (?o - thing ?p - pot)
    :precondition (and
      (holding ?o)
      (uncovered ?p))
    :effect (and
      (hand_free)
      (not (holding ?o))
      (in_pot ?o ?p)))
  (:action put_lid_on
    :parameters (?l - lid ?p - pot)
    :precondition (and
      (holding ?l)
      (uncovered ?p))
    :effect (and
      (hand_free)
      (not (holding ?l))
      (lid_on ?l ?p)
      (not (uncovered ?p))))
  (:action put_lid_on_table
    :parameters (?l - lid ?t - table)
    :precondition (and
      (holding ?l))
    :effect (and
      (hand_free)
      (not (holding ?l))
      (on_table ?l ?t)))
  (:action put_on_rack
    :parameters (?o - thing ?r - rack)
    :precondition (and
      (holding ?o))
    :effect (and
      (hand_free)
      (not (holding ?o))
      (on_rack ?o ?r)))
  (:action put_on_table
    :parameters (?o - item ?t - table)
    :precondition (and
      (holding ?o))
    :effect (and
      (hand_free)
      (not (holding ?o))
      (on_table ?o ?t)))
  (:action remove_lid
    :parameters (?l - lid ?p - pot)
    :precondition (and
      (hand_free)
      (lid_on ?l ?p))
    :effect (and
      (not (hand_free))
      (holding ?l)
      (not (lid_on ?l ?p))
      (uncovered ?p)))
  (:action scrunch_cloth
    :parameters (?c - cloth ?t - table)
    :precondition (and
      (flat ?c)
      (hand_free)
      (on_table ?c ?t))
    :effect (and
      (not (flat ?c))
      (scrunched ?c)))
  (:action slide_box
    :parameters (?x - box ?from ?to - spot)
    :precondition (and
      (at ?x ?from)
      (hand_free))
    :effect (and
      (not (at ?x ?from))
      (at ?x ?to)))
  (:action stack
    :parameters (?b ?c - block)
    :precondition (and
      (clear ?c)
      (holding ?b))
    :effect (and
      (clear ?b)
      (not (clear ?c))
      (hand_free)
      (not (holding ?b))
      (on_block ?b ?c)))
  (:action stir_bowl
    :parameters (?u - utensil ?b - bowl)
    :precondition (and
      (holding ?u))
    :effect (and
      (stirred ?b)))
  (:action turn_off
    :parameters (?a - appliance)
    :precondition (and
      (hand_free)
      (switched_on ?a))
    :effect (and
      (switched_off ?a)
      (not (switched_on ?a))))
  (:action turn_on
    :parameters (?a - appliance)
    :precondition (and
      (hand_free)
      (has_switch ?a)
      (switched_off ?a))
    :effect (and
      (not (switched_off ?a))
      (switched_on ?a)))
  (:action unstack
    :parameters (?b ?c - block)
    :precondition (and
      (clear ?b)
      (hand_free)
      (on_block ?b ?c))
    :effect (and
      (not (clear ?b))
      (clear ?c)
      (not (hand_free))
      (holding ?b)
      (not (on_block ?b ?c))))
  (:action wipe_surface
    :parameters (?c - cloth ?s - surface)
    :precondition (and
      (dirty ?s)
      (holding ?c))
    :effect (and
      (clean ?s)
      (not (dirty ?s)))))
