# expect: EMA-SPEC-004 7:48
# expect: EMA-SPEC-004 9:24
# A bare number where a dimension is expected is refused (read as SI it would be 0.5 m);
# dimensionless fields (the damping, a gain ratio, a share) take one.
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
dynamics: {damping: 0.7, harmonic: {amplitude: 0.5, bands: [{from: 0 Hz, to: 2 Hz, gain: {min: 0.9}}]}}
limits:
  actuator: {max_load: "28000"}
