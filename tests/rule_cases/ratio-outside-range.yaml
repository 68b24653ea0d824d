# rule: EMA-MOT-005
# expect: EMA-MOT-005 10:50
# At ratio 9.5 the motor drives 28 kN (29.8 kN) and reaches 70 mm/s (105 mm/s) and 2 m/s^2 (14.7 m/s^2)
# each alone, but not the load and the acceleration together with its rotor reflected (eq 19: from 10.6).
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN, max_speed: 70 mm/s, max_acceleration: 2 m/s^2}
motor: {peak_torque: 2.5 N*m, rotor_inertia: 1.5e-5 kg*m^2, max_speed: 12000 rpm}
transmission: {screw_pitch: 5 mm, reducer_ratio: 9.5}
