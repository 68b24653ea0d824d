# rule: EMA-MOT-003
# expect: none
# The aileron's rotor: 11 m/s^2 at the output, far above 0.08 m/s^2 (inertia is negligible, paper 4.5.2).
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_acceleration: 0.08 m/s^2}
motor: {peak_torque: 2.5 N*m, rotor_inertia: 1.5e-5 kg*m^2}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
