(define (problem combo-09)
  (:domain meta)
  (:objects
    pink_block red_block white_block - block
    yellow_bowl - bowl
    purple_drawer red_drawer - drawer
    carrot notebook ruler salt_shaker whisk - item
    green_pot_lid - lid
    green_pot - pot
    rack - rack
    table - surface)
  (:init
    (clean table)
    (drawer_closed purple_drawer)
    (drawer_closed red_drawer)
    (hand_free)
    (inside notebook purple_drawer)
    (inside salt_shaker red_drawer)
    (inside whisk red_drawer)
    (is_clear red_block)
    (is_clear white_block)
    (lid_on green_pot_lid green_pot)
    (on_rack yellow_bowl rack)
    (on_table carrot)
    (on_table pink_block)
    (on_table ruler)
    (on_table white_block)
    (on_top_of red_block pink_block))
  (:goal (and
    (inside ruler purple_drawer)
    (inside_pot carrot green_pot)
    (on_table pink_block)
    (on_table red_block)
    (on_table white_block)
    (stirred yellow_bowl))))
