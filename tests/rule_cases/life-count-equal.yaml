# rule: EMA-LIFE-001
# expect: none
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
endurance: {life_flights: 20000}
mission:
  profiles:
    - {id: short, file: life-count-equal.yaml, count: 5000, at: actuator}
    - {id: long, file: life-count-equal.yaml, count: 15000, at: actuator}
