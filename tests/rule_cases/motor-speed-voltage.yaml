# rule: EMA-MOT-002
# expect: EMA-MOT-002 7:25
# 12000 rpm, but 48 V / 0.1 V*s/rad = 480 rad/s (eq 3): 31.8 mm/s, below 70 mm/s.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_speed: 70 mm/s}
motor: {max_speed: 12000 rpm, max_voltage: 48 V, torque_constant: 0.1 N*m/A}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
