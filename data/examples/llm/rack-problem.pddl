(define (problem bowl-to-table)
  (:domain rack_bowl)
  (:objects
    rack1 - rack
    arm - robot
    table1 - table
    bowl)
  (:init
    (clear_surface table1)
    (hand_free arm)
    (on_rack bowl rack1))
  (:goal (and
    (hand_free arm)
    (on_table bowl table1))))
