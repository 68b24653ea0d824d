# rule: EMA-LIFE-003
# expect: none
# 40 000 h of flights plus 5 % of ground running: within the 10 % tolerance.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
endurance: {life_flights: 20000, flight_duration: 2 h, life_hours: 42000 h}
