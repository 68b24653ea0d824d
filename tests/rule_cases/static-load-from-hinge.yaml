# rule: EMA-TRN-001
# expect: EMA-TRN-001 10:37
# The hinge moment through the 3-bar's least ratio (69 mm/rad) gives 27.4 kN: above a 25 kN rating.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  hinge: {max_load: 1.9 kN*m}
kinematics:
  three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, actuator_pivot: [-350 mm, 40 mm]}
transmission: {rolling_static_load: 25 kN}
