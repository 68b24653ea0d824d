# rule: EMA-THM-003
# expect: none
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {travel: [-35 mm, 35 mm]}
kinematics:
  three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, actuator_pivot: [-350 mm, 40 mm]}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
motor: {torque_constant: 0.1 N*m/A, winding_resistance: 0.5 ohm, nominal_torque: 0.9 N*m, insulation_class: F}
thermal: {model: one_body, time_constant: 15 min, ambient_temperature: 70 degC, resistance: 6 K/W}
mission:
  profiles:
    - id: flight
      file: profiles/aileron-flight.csv.gz
      count: 20000
      columns: {time: t, position: beta, load: moment, q: q, alpha: alpha, phase: phase}
      units: {position: deg, alpha: deg}
      adapt: {dynamics: false}
