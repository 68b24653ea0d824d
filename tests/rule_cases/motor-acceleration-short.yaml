# rule: EMA-MOT-003
# expect: EMA-MOT-003 7:32
# 2.5 N*m on 1.5e-3 kg*m^2 through 5 mm / (2 pi 12): 0.11 m/s^2, below 5 m/s^2.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_acceleration: 5 m/s^2}
motor: {peak_torque: 2.5 N*m, rotor_inertia: 1.5e-3 kg*m^2}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
