# rule: EMA-CMP-010
# expect: EMA-CMP-010 9:43
# deep
# The shipped flight (its moment column read as N) over 5 mm^2: ranges up to 358 MPa, damage 27 on a slope-5 curve.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {travel: [-35 mm, 35 mm]}
housing: {section_area: 5 mm^2, sn_range: 100 MPa, sn_cycles: 1000000, sn_slope: 5}
mission:
  profiles:
    - id: flight
      file: profiles/aileron-flight.csv.gz
      count: 20000
      at: actuator
      columns: {time: t, position: beta, load: moment}
      units: {position: mm}
      adapt: {dynamics: false}
