# rule: EMA-TRN-002
# expect: none
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN, stall_load: 32 kN}
transmission: {buckling_load: 50 kN}
