# rule: EMA-CMP-001
# expect: none
# 20 mm root over 300 mm, fixed-pinned: 80 % of 29 000 rpm, against 840 rpm (70 mm/s on 5 mm).
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_speed: 70 mm/s}
transmission: {screw_pitch: 5 mm}
screw: {root_diameter: 20 mm, free_length: 300 mm, end_fixity: fixed-pinned}
