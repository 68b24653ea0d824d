# rule: EMA-CMP-010
# expect: none
# deep
# The shipped flight (its moment column read as N) over 20 mm^2: ranges up to 90 MPa, damage 0.027 on a slope-5 curve.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {travel: [-35 mm, 35 mm]}
housing: {section_area: 20 mm^2, sn_range: 100 MPa, sn_cycles: 1000000, sn_slope: 5}
mission:
  profiles:
    - id: flight
      file: profiles/aileron-flight.csv.gz
      count: 20000
      at: actuator
      columns: {time: t, position: beta, load: moment}
      units: {position: mm}
      adapt: {dynamics: false}
