# rule: EMA-DYN-006
# expect: none
# deep
# wn from the low band's phase, the paper's bounds from the top band (eq 8-9): met there.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
dynamics:
  damping: 0.7
  harmonic:
    amplitude: 0.1 mm
    bands:
      - {from: 0 Hz, to: 0.5 Hz, phase: {min: -10 deg}}
      - {from: 3 Hz, to: 4 Hz, gain: {min: -20 dB}}
