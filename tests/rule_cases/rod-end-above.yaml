# rule: EMA-TRN-003
# expect: EMA-TRN-003 8:62
# 28 kN over 100 mm^2 is 280 MPa, above 150 MPa.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN}
transmission: {rod_end_area: 100 mm^2, rod_end_max_pressure: 150 MPa}
