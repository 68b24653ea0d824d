# rule: EMA-LIFE-001
# expect: EMA-LIFE-001 6:27
# Two profiles counting 15 000 flights against a life of 20 000.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
endurance: {life_flights: 20000}
mission:
  profiles:
    - {id: short, file: life-count-under.yaml, count: 5000, at: actuator}
    - {id: long, file: life-count-under.yaml, count: 10000, at: actuator}
