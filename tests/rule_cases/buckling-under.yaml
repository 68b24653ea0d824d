# rule: EMA-TRN-002
# expect: none
# 70 kN against the column's requirement, the default factor 2 times the 32 kN stall load: 64 kN.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN, stall_load: 32 kN}
transmission: {buckling_load: 70 kN}
