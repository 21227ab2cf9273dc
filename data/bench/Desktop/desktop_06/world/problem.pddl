(define (problem desktop-06)
  (:domain skills)
  (:objects
    notebook - book
    napkin - cloth
    invoice report - document
    brown_drawer red_drawer white_drawer - drawer
    desk - table
    ruler scissors - tool)
  (:init
    (drawer_closed brown_drawer)
    (drawer_closed red_drawer)
    (drawer_closed white_drawer)
    (flat napkin)
    (hand_free)
    (in_drawer scissors brown_drawer)
    (on_table invoice desk)
    (on_table napkin desk)
    (on_table notebook desk)
    (on_table report desk)
    (on_table ruler desk))
  (:goal (and
    (drawer_closed red_drawer)
    (drawer_closed white_drawer)
    (folded napkin)
    (in_drawer invoice red_drawer)
    (in_drawer notebook white_drawer)
    (in_drawer report red_drawer)
    (on_table scissors desk))))
