# rule: EMA-MOT-004
# expect: EMA-MOT-004 15:48
# At the hinge: 0 -> 10 deg moves the rod 13.94 mm (|AB| 352.28 -> 338.34 mm by the law of
# cosines on the 3-bar), which in 0.05 s needs 4 x0 / tm^2 = 22.3 m/s^2 (eq 10); the heavy
# 1.5e-3 kg*m^2 rotor gives 0.11 m/s^2 at the rod.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
motor: {peak_torque: 2.5 N*m, rotor_inertia: 1.5e-3 kg*m^2, max_speed: 12000 rpm}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
kinematics:
  three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, actuator_pivot: [-350 mm, 40 mm]}
dynamics:
  at: hinge
  steps:
    - {from: 0 deg, to: 10 deg, response_time: 0.05 s}
