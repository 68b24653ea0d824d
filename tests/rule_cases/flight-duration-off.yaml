# rule: EMA-LIFE-002
# expect: EMA-LIFE-002 7:51
# deep
# The issue's case: the 4485 s synthetic flight stated as a 2 h flight.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
endurance: {life_flights: 20000, flight_duration: 2 h}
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
