# rule: EMA-MOT-006
# expect: none
# deep
# The aileron's 0.9 N*m against the 0.39 N*m the flight needs.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {travel: [-35 mm, 35 mm]}
kinematics:
  three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, actuator_pivot: [-350 mm, 40 mm]}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
motor: {peak_torque: 2.5 N*m, nominal_torque: 0.9 N*m}
thermal: {model: one_body, time_constant: 15 min}
mission:
  profiles:
    - id: flight
      file: profiles/aileron-flight.csv.gz
      count: 20000
      columns: {time: t, position: beta, load: moment, q: q, alpha: alpha, phase: phase}
      units: {position: deg, alpha: deg}
      adapt: {dynamics: false}
