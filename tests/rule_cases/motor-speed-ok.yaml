# rule: EMA-MOT-002
# expect: none
# 12000 rpm through 5 mm / 12: 83.3 mm/s; 270 V / 0.1: 2700 rad/s.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_speed: 70 mm/s}
motor: {max_speed: 12000 rpm, max_voltage: 270 V, torque_constant: 0.1 N*m/A}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
