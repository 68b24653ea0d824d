# rule: EMA-CMP-011
# expect: none
# deep
# the same flight through a twentieth of the network (0.05 + 0.2 K/W): swings up to 9 K, damage 1.0e-5
# (the single-pulse estimate: 7 K, 2.6e-6).
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {travel: [-35 mm, 35 mm]}
motor: {torque_constant: 0.05 N*m/A}
transmission: {screw_pitch: 5 mm}
power_electronics: {threshold_voltage: 1 V, on_resistance: 50 mohm, foster_resistances: [0.05 K/W, 0.2 K/W],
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
