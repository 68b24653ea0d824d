# rule: EMA-LIFE-003
# expect: EMA-LIFE-003 6:68
# 20 000 flights of 2 h are 40 000 h, not 60 000 h.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
endurance: {life_flights: 20000, flight_duration: 2 h, life_hours: 60000 h}
