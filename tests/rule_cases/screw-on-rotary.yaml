# rule: EMA-CMP-009
# expect: EMA-CMP-009 6:8
# a screw section on a rotary actuator.
emaspec: 1
actuator: {id: A, name: Rudder, motion: rotary}
screw: {root_diameter: 20 mm, free_length: 300 mm, end_fixity: fixed-pinned}
