# rule: EMA-MOT-006
# expect: EMA-MOT-006 12:47
# deep
# The shipped flight's filtered RMS load (5.3 kN, one body 15 min) needs 0.39 N*m at the motor.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {travel: [-35 mm, 35 mm]}
kinematics:
  three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, actuator_pivot: [-350 mm, 40 mm]}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
motor: {peak_torque: 2.5 N*m, nominal_torque: 0.2 N*m}
thermal: {model: one_body, time_constant: 15 min}
mission:
  profiles:
    - id: flight
      file: profiles/aileron-flight.csv.gz
      count: 20000
      columns: {time: t, position: beta, load: moment, q: q, alpha: alpha, phase: phase}
      units: {position: deg, alpha: deg}
      adapt: {dynamics: false}
