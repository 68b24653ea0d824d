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
