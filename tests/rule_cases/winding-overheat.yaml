# rule: EMA-THM-002
# expect: EMA-THM-002 12:84
# deep
# The stall step (5.5 kN, 2400 s) loses 8.2 W: 70 degC + 7 K/W x 8.2 W x 0.93 = 124 degC, above class B's 120.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {travel: [-35 mm, 35 mm]}
kinematics:
  three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, actuator_pivot: [-350 mm, 40 mm]}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
motor: {torque_constant: 0.1 N*m/A, winding_resistance: 0.5 ohm, insulation_class: B}
thermal: {model: one_body, time_constant: 15 min, ambient_temperature: 70 degC, resistance: 7 K/W}
mission:
  profiles:
    - id: flight
      file: profiles/aileron-flight.csv.gz
      count: 20000
      columns: {time: t, position: beta, load: moment, q: q, alpha: alpha, phase: phase}
      units: {position: deg, alpha: deg}
      adapt: {dynamics: false}
