# rule: EMA-MOT-002
# expect: EMA-MOT-002 7:25
# 3000 rpm through 5 mm / 12: 20.8 mm/s, below 70 mm/s.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_speed: 70 mm/s}
motor: {max_speed: 3000 rpm}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
