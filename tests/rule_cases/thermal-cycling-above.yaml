# rule: EMA-CMP-011
# expect: EMA-CMP-011 12:89
# deep
# the flight streamed through 0.05 N*m/A, 1 V + 50 mOhm, 1 + 4 K/W: the junction swings up to 168 K
# (hottest 238 degC), CIPS 2008 damage 5.8 over the life (the single-pulse estimate: 140 K, 1.6).
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {travel: [-35 mm, 35 mm]}
motor: {torque_constant: 0.05 N*m/A}
transmission: {screw_pitch: 5 mm}
power_electronics: {threshold_voltage: 1 V, on_resistance: 50 mohm, foster_resistances: [1 K/W, 4 K/W],
                    foster_time_constants: [50 ms, 1 s], coolant_temperature: 70 degC}
mission:
  profiles:
    - id: flight
      file: profiles/aileron-flight.csv.gz
      count: 20000
      at: actuator
      columns: {time: t, position: beta, load: moment}
      units: {position: mm}
      adapt: {dynamics: false}
