# rule: EMA-MOT-004
# expect: EMA-MOT-004 10:47
# 0.5 mm in 0.02 s needs 5 m/s^2 (eq 10); a heavy 1.5e-3 kg*m^2 rotor leaves 0.11 m/s^2.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
motor: {peak_torque: 2.5 N*m, rotor_inertia: 1.5e-3 kg*m^2, max_speed: 12000 rpm}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
dynamics:
  steps:
    - {from: 0 mm, to: 0.5 mm, response_time: 0.02 s}
