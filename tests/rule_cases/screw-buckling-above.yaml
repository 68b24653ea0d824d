# rule: EMA-CMP-003
# expect: EMA-CMP-003 8:24
# 12 mm root over 600 mm, pinned-pinned: Euler 5.75 kN against 2 x 28 kN.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN}
screw: {root_diameter: 12 mm, free_length: 600 mm, end_fixity: pinned-pinned}
