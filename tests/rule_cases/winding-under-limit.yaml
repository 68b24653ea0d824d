# rule: EMA-THM-002
# expect: none
# deep
# The same under class F (145 degC for the winding mean), and with R1 + R2 of a two-body model.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {travel: [-35 mm, 35 mm]}
kinematics:
  three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, actuator_pivot: [-350 mm, 40 mm]}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
motor: {torque_constant: 0.1 N*m/A, winding_resistance: 0.5 ohm, insulation_class: F}
thermal: {model: two_body, R1: 2 K/W, R2: 4 K/W, C1: 50 J/K, C2: 100 J/K, ambient_temperature: 70 degC}
mission:
  profiles:
    - id: flight
      file: profiles/aileron-flight.csv.gz
      count: 20000
      columns: {time: t, position: beta, load: moment, q: q, alpha: alpha, phase: phase}
      units: {position: deg, alpha: deg}
      adapt: {dynamics: false}
