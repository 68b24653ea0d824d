# rule: EMA-MOT-001
# expect: EMA-MOT-001 7:24
# The drive's 10 A give 1 N*m, below the motor's own 2.5 N*m: the current decides.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN}
motor: {peak_torque: 2.5 N*m, torque_constant: 0.1 N*m/A, max_current: 10 A}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
