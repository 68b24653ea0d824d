# rule: EMA-MOT-001
# expect: EMA-MOT-001 8:24
# expect: EMA-MOT-001 8:43
# 1 N*m through 5 mm / (2 pi 12) at 90 %: 13.6 kN driven, 16.8 kN held.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN, stall_load: 32 kN}
motor: {peak_torque: 1 N*m}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
