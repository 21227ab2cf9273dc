(define (problem combo-09)
  (:domain skills)
  (:objects
    pink_block red_block white_block - block
    notebook - book
    yellow_bowl - bowl
    purple_drawer red_drawer - drawer
    carrot - food
    green_pot_lid - lid
    green_pot - pot
    rack - rack
    table - table
    ruler salt_shaker - tool
    whisk - utensil)
  (:init
    (clear red_block)
    (clear white_block)
    (drawer_closed purple_drawer)
    (drawer_closed red_drawer)
    (hand_free)
    (in_drawer notebook purple_drawer)
    (in_drawer salt_shaker red_drawer)
    (in_drawer whisk red_drawer)
    (lid_on green_pot_lid green_pot)
    (on_block red_block pink_block)
    (on_rack yellow_bowl rack)
    (on_table carrot table)
    (on_table pink_block table)
    (on_table ruler table)
    (on_table white_block table))
  (:goal (and
    (in_drawer ruler purple_drawer)
    (in_pot carrot green_pot)
    (on_table pink_block table)
    (on_table red_block table)
    (on_table white_block table)
    (stirred yellow_bowl))))
