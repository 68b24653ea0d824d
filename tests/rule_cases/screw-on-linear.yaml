# rule: EMA-CMP-009
# expect: none
# the same screw on a linear actuator.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
screw: {root_diameter: 20 mm, free_length: 300 mm, end_fixity: fixed-pinned}
