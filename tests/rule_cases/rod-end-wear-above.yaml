# rule: EMA-CMP-012
# expect: EMA-CMP-012 11:27
# deep
# The shipped flight through the aileron's 3-bar: Archard's 0.75 mm at 1e-15 m^3/(N*m), against 0.1 mm.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  hinge: {travel: [-25 deg, 20 deg]}
transmission: {rod_end_area: 300 mm^2, rod_end_max_pressure: 150 MPa}
rod_end: {ball_diameter: 30 mm, friction_coefficient: 0.1, wear_rate: 1e-15 m^3/(N*m),
          wear_allowance: 0.1 mm}
kinematics:
  three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, actuator_pivot: [-350 mm, 40 mm]}
mission:
  profiles:
    - id: flight
      file: profiles/aileron-flight.csv.gz
      count: 20000
      columns: {time: t, position: beta, load: moment}
      units: {position: deg, load: N*m}
      adapt: {dynamics: false}
