# rule: EMA-CMP-005
# expect: none
# 28 kN on 550 mm^2 and 42 N*m of rod-end friction over 4 300 mm^3: 60.7 MPa, times 1.5, against 450 MPa.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {max_load: 28 kN}
rod_end: {ball_diameter: 30 mm, friction_coefficient: 0.1}
housing: {section_area: 550 mm^2, section_modulus: 4300 mm^3, yield_strength: 450 MPa, safety_factor: 1.5}
