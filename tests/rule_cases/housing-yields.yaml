# rule: EMA-CMP-005
# expect: EMA-CMP-005 8:51
# 28 kN on 100 mm^2: 280 MPa against 250 MPa.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN}
housing: {section_area: 100 mm^2, yield_strength: 250 MPa}
