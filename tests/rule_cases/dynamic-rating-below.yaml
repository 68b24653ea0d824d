# rule: EMA-TRN-005
# expect: EMA-TRN-005 11:56
# deep
# The aileron's flight at the actuator, 20 000 times: F_RMC 354.7 N over 2.713e7 screw
# revolutions of a 5 mm lead needs C_a >= 354.7 N (27.13)^(1/3) = 1066 N (ISO 3408-5);
# a 500 N screw lasts (500 / 354.7)^3 10^6 = 2.8e6 revolutions.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {travel: [-35 mm, 35 mm]}
transmission: {screw_pitch: 5 mm, dynamic_load_rating: 500 N}
endurance: {life_flights: 20000}
mission:
  profiles:
    - id: flight
      file: profiles/aileron-flight.csv.gz
      count: 20000
      at: actuator
      columns: {time: t, position: beta, load: moment}
      units: {position: mm}
      adapt: {dynamics: false}
