(define (problem combo-11)
  (:domain skills)
  (:objects
    lamp - appliance
    blue_block green_block white_block - block
    mug - cup
    green_drawer - drawer
    rack - rack
    table - table
    calculator ruler scissors - tool)
  (:init
    (clear blue_block)
    (clear green_block)
    (clear white_block)
    (drawer_closed green_drawer)
    (hand_free)
    (has_switch lamp)
    (on_rack scissors rack)
    (on_table blue_block table)
    (on_table calculator table)
    (on_table green_block table)
    (on_table mug table)
    (on_table ruler table)
    (on_table white_block table)
    (switched_off lamp))
  (:goal (and
    (drawer_closed green_drawer)
    (in_drawer calculator green_drawer)
    (on_block green_block white_block)
    (on_rack mug rack)
    (on_table blue_block table)
    (on_table white_block table)
    (switched_on lamp))))
