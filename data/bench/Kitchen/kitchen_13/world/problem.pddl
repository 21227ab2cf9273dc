(define (problem kitchen-13)
  (:domain skills)
  (:objects
    yellow_bowl - bowl
    sponge - cloth
    white_drawer - drawer
    rack - rack
    counter - surface
    table - table
    cutting_board knife - tool
    spoon - utensil)
  (:init
    (dirty counter)
    (drawer_closed white_drawer)
    (flat sponge)
    (hand_free)
    (in_drawer sponge white_drawer)
    (on_rack cutting_board rack)
    (on_rack knife rack)
    (on_rack yellow_bowl rack)
    (on_table spoon table))
  (:goal (and
    (clean counter)
    (on_table cutting_board table)
    (stirred yellow_bowl))))
