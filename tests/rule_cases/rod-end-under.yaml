# rule: EMA-TRN-003
# expect: none
# 32 kN over 300 mm^2 is 107 MPa, under 150 MPa.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN, stall_load: 32 kN}
transmission: {rod_end_area: 300 mm^2, rod_end_max_pressure: 150 MPa}
