# rule: EMA-TRN-002
# expect: EMA-TRN-002 8:31
# The issue's case: a 5 kN buckling load against a 28 kN max load.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN}
transmission: {buckling_load: 5 kN}
