# rule: EMA-MOT-004
# expect: none
# At the hinge: 0 -> 10 deg moves the rod 13.94 mm through the 3-bar; in 0.5 s that needs
# 0.223 m/s^2 (eq 10) of the 11 m/s^2 a 1.5e-5 kg*m^2 rotor gives, then 28.0 mm/s (eq 11) of
# the 83 mm/s the motor reaches at 12000 rpm.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
motor: {peak_torque: 2.5 N*m, rotor_inertia: 1.5e-5 kg*m^2, max_speed: 12000 rpm}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
kinematics:
  three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, actuator_pivot: [-350 mm, 40 mm]}
dynamics:
  at: hinge
  steps:
    - {from: 0 deg, to: 10 deg, response_time: 0.5 s}
