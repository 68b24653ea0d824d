# rule: EMA-CMP-007
# expect: none
# 18.6 A against 40 A modules.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN}
motor: {torque_constant: 0.1 N*m/A}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12}
power_electronics: {current_rating: 40 A}
