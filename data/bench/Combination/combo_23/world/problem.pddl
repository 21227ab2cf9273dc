(define (problem combo-23)
  (:domain skills)
  (:objects
    lamp - appliance
    blue_block green_block orange_block purple_block - block
    brown_bowl - bowl
    mug - cup
    letter receipt - document
    pink_drawer - drawer
    potato - food
    pink_pot_lid - lid
    pink_pot - pot
    rack - rack
    table - table
    cutting_board scissors - tool)
  (:init
    (clear blue_block)
    (clear orange_block)
    (clear purple_block)
    (drawer_closed pink_drawer)
    (hand_free)
    (has_switch lamp)
    (in_bowl mug brown_bowl)
    (in_bowl scissors brown_bowl)
    (in_pot potato pink_pot)
    (lid_on pink_pot_lid pink_pot)
    (on_block orange_block green_block)
    (on_rack brown_bowl rack)
    (on_rack cutting_board rack)
    (on_table blue_block table)
    (on_table green_block table)
    (on_table letter table)
    (on_table purple_block table)
    (on_table receipt table)
    (switched_off lamp))
  (:goal (and
    (drawer_closed pink_drawer)
    (in_bowl potato brown_bowl)
    (in_drawer letter pink_drawer)
    (in_drawer receipt pink_drawer)
    (on_block blue_block purple_block)
    (on_block orange_block blue_block)
    (on_block purple_block green_block)
    (on_table cutting_board table)
    (on_table green_block table)
    (switched_on lamp))))
