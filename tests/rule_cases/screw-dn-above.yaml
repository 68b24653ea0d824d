# rule: EMA-CMP-002
# expect: EMA-CMP-002 9:42
# 40 mm nut at 2 100 rpm: 84 000 mm*rpm against a 50 000 limit.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_speed: 70 mm/s}
transmission: {screw_pitch: 2 mm}
screw: {nominal_diameter: 40 mm, max_dn: 50000 mm*rpm}
