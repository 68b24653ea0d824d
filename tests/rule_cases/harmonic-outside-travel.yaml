# rule: EMA-SPEC-019
# expect: EMA-SPEC-019 10:16
# The harmonic demand x0 sin(w t) about zero (paper eq 1) reaches beyond the travel.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {travel: [-30 mm, 40 mm]}
dynamics:
  harmonic:
    amplitude: 35 mm
    bands:
      - {from: 0 Hz, to: 1 Hz, gain: {min: -3 dB}}
