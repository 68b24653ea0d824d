# rule: EMA-MOT-001
# expect: none
# The aileron's 2.5 N*m (and K_m I_max = 2.5 N*m): 33.9 kN driven, 41.9 kN held.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN, stall_load: 32 kN}
motor: {peak_torque: 2.5 N*m, torque_constant: 0.1 N*m/A, max_current: 25 A}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
