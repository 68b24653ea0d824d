# rule: EMA-LIFE-002
# expect: none
# deep
# 4485 s against 80 min (4800 s): 6.6 % off, within the 10 % tolerance.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
endurance: {life_flights: 20000, flight_duration: 80 min}
mission:
  profiles:
    - id: flight
      file: profiles/aileron-flight.csv.gz
      count: 20000
      columns: {time: t, position: beta, load: moment}
      units: {position: deg}
limits:
  actuator: {travel: [-35 mm, 35 mm]}
kinematics:
  three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, actuator_pivot: [-350 mm, 40 mm]}
