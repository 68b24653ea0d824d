# rule: EMA-TRN-002
# expect: EMA-TRN-002 9:31
# 50 kN carries the 32 kN stall load, but not the column's requirement the document states: the
# default factor 2 times it, 64 kN (emaspec.report.components: one buckling shall).
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN, stall_load: 32 kN}
transmission: {buckling_load: 50 kN}
