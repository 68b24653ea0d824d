# rule: EMA-MOT-004
# expect: EMA-MOT-004 10:48
# 30 mm in 1.6 s needs 18.8 mm/s (eq 11); 1000 rpm through 5 mm / 12 gives 6.9 mm/s.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
motor: {peak_torque: 2.5 N*m, rotor_inertia: 1.5e-5 kg*m^2, max_speed: 1000 rpm}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
dynamics:
  steps:
    - {from: -15 mm, to: 15 mm, response_time: 1.6 s}
