# rule: EMA-MOT-004
# expect: none
# The aileron's steps with its motor.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
motor: {peak_torque: 2.5 N*m, rotor_inertia: 1.5e-5 kg*m^2, max_speed: 12000 rpm}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
dynamics:
  steps:
    - {from: 0 mm, to: 0.5 mm, response_time: 0.2 s, overshoot: 5 %}
    - {from: -15 mm, to: 15 mm, response_time: 1.6 s, overshoot: 2 %}
