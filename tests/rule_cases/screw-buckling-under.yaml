# rule: EMA-CMP-003
# expect: none
# 20 mm root over 300 mm, pinned column, 800 MPa: Johnson (slenderness 60 under 71.3), 162 kN against 2 x 32 kN.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN, stall_load: 32 kN}
screw: {root_diameter: 20 mm, free_length: 300 mm, end_fixity: fixed-pinned, column_fixity: pinned-pinned,
        yield_strength: 800 MPa}
