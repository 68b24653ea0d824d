# rule: EMA-CMP-002
# expect: none
# 25 mm nut at 840 rpm: 21 000 mm*rpm against a catalogue 160 000.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_speed: 70 mm/s}
transmission: {screw_pitch: 5 mm}
screw: {nominal_diameter: 25 mm, max_dn: 160000 mm*rpm}
