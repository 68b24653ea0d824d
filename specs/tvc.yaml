# yaml-language-server: $schema=emaspec.schema.json
# Thrust-vector-control actuator: the paper's section 4.1.2, tables 1 and 2, as written there.
emaspec: 1
actuator:
  id: TVC-01
  name: Thrust vector control actuator
  motion: rotary
document:
  number: TVC-01-RS-001
  status: draft
  organisation: Example launcher programme
  prepared_by: {name: A. Martin, role: Actuation systems engineer}
  revisions:
    - {revision: A, date: 2026-05-04, description: "Paper 4.1.2, tables 1 and 2, as written there.", author: A. Martin}
dynamics:
  damping: 0.7
  harmonic:
    amplitude: 0.1 deg
    bands:
      - {from: 0 Hz, to: 0.4 Hz, gain: {min: -0.7 dB, max: 0.7 dB}, phase: {min: -6.5 deg}}
      - {from: 0.4 Hz, to: 2 Hz, gain: {min: -0.7 dB, max: 0.7 dB}, phase: {min: -36.5 deg}}
      - {from: 2 Hz, to: 3 Hz, gain: {min: -1.5 dB, max: 1.5 dB}, phase: {min: -52 deg}}
      - {from: 5 Hz, to: 7 Hz, gain: {min: -5 dB, max: 1.6 dB}, phase: {min: -75 deg}}
  steps:
    - {from: 0 deg, to: 0.5 deg, response_time: 0.12 s, overshoot: 13 %}
    - {from: 0 deg, to: 1.0 deg, response_time: 0.15 s, overshoot: 9 %}
    - {from: 1 deg, to: 4.5 deg, response_time: 0.38 s, overshoot: 6 %}
    - {from: 0 deg, to: 5.5 deg, response_time: 0.571 s, overshoot: 5 %}
power_electronics:              # not in the paper's tables: the 270 V drive of the TVC actuator
  bus_voltage: 270 V
  bus_overshoot: 20 %           # commutation spikes and the energy the nozzle's load regenerates
  breakdown_voltage: 600 V
  # no motor or reducer in the paper's TVC tables: the current and the switching frequency need them
