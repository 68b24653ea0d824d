# rule: EMA-CMP-007
# expect: EMA-CMP-007 10:37
# 28 kN through 5 mm / 12: 1.857 N*m, 18.6 A at 0.1 N*m/A, against 10 A.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN}
motor: {torque_constant: 0.1 N*m/A}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12}
power_electronics: {current_rating: 10 A}
