# rule: EMA-CMP-001
# expect: EMA-CMP-001 9:24
# A long slender screw: 8 mm root over 1.5 m, fixed-free, whirls at 153 rpm; 70 mm/s on a 2 mm lead asks 2 100 rpm.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_speed: 70 mm/s}
transmission: {screw_pitch: 2 mm}
screw: {root_diameter: 8 mm, free_length: 1.5 m, end_fixity: fixed-free}
