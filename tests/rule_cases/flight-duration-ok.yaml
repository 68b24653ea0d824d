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
