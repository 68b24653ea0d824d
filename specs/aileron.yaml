# yaml-language-server: $schema=emaspec.schema.json
# Aileron primary-flight-control EMA: the paper's long-life, low-dynamics case (sections 4.2-4.6).
# The paper gives only its headline figures (about 2 kW peak power at 70 mm/s, section 4.5.2;
# a 10-20 min motor time constant, 4.6.1; +50 % rest time, 4.6.2). Every other value below is a
# plausible figure for an aileron of a regional or single-aisle aircraft, chosen so that the
# sections agree with each other; the comment beside each says how it was chosen.
emaspec: 1

actuator:
  id: AIL-01
  name: Aileron primary flight control actuator
  motion: linear                # a roller-screw rod on a 3-bar mechanism (paper fig 15)
  description: >-
    Linear electromechanical actuator driving the outboard aileron through a 3-bar
    mechanism; parallel-axis gear drive (paper fig 1, right).

document:                       # document control: the title block and the revision history
  number: AIL-01-RS-001
  status: in review
  organisation: Example Aircraft Company, actuation systems
  classification: Company confidential
  distribution: For the actuator supplier's engineering team; not to be passed on without written consent.
  prepared_by: [{name: A. Martin, role: Actuation systems engineer}]   # a list, or one {name, role}
  checked_by: [{name: B. Leroy, role: Flight controls lead}]
  approved_by: [{name: C. Duval, role: "Chief engineer, flight controls"}]
  revisions:                    # oldest first; the last one is this document's revision and date
    - {revision: A, date: 2026-03-02, description: First issue for the supplier consultation., author: A. Martin}
    - {revision: B, date: 2026-06-15, description: Stall load and acceleration limits added; life 20 000 flights., author: A. Martin}

dynamics:
  at: actuator                  # positions below are rod positions
  harmonic:
    amplitude: 0.1 mm           # small-signal amplitude, 0.3 % of the half stroke
    bands:
      # a 2-3 Hz position loop, at the low end of the paper's 2-10 Hz range (4.1.1)
      - {id: bode-low, from: 0 Hz, to: 1 Hz, gain: {min: -1 dB, max: 1 dB}, phase: {min: -20 deg}}
      - {id: bode-mid, from: 1 Hz, to: 2 Hz, gain: {min: -2 dB, max: 1 dB}, phase: {min: -45 deg}}
      - {id: bode-high, from: 2 Hz, to: 3 Hz, gain: {min: -3 dB, max: 2 dB}, phase: {min: -70 deg}}
  steps:
    # a low-dynamics primary flight control actuator (paper 4: "long lifetime with low dynamics")
    # small step: sets the acceleration need (eq 10): 4 * 0.5 mm / (0.2 s)^2 = 0.05 m/s^2
    - {id: small-step, from: 0 mm, to: 0.5 mm, response_time: 0.2 s, overshoot: 5 %}
    # large step: with that acceleration, eq 11 asks 30 mm/s, under the 70 mm/s limit
    - {id: large-step, from: -15 mm, to: 15 mm, response_time: 1.6 s, overshoot: 2 %}

limits:
  hinge:
    travel: [-25 deg, 20 deg]   # aileron deflection range, up negative
    max_speed: 45 deg/s         # ~ 70 mm/s over the 80 mm arm (0.875 rad/s = 50 deg/s), with margin
    max_load: 1.9 kN*m          # 27.4 kN at -25 deg, where the 3-bar ratio is least (69 mm/rad)
    max_acceleration: 40 deg/s^2 # with 45 deg/s: 0.078 m/s^2 at the rod (ratio-change term included)
  actuator:
    max_load: 28 kN             # 2 kW peak power / 70 mm/s = 28.6 kN (paper 4.5.2)
    max_speed: {value: 70 mm/s, id: AIL-01-SPEED}  # paper 4.5.2; an id of its own (any limit can take one)
    max_acceleration: 0.08 m/s^2 # above the 0.05 m/s^2 the steps need; keeps inertia under 1 % (4.5.2)
    stall_load: 32 kN           # held at zero speed (gust, jammed neighbour surface)
    travel: [-35 mm, 35 mm]     # covers the 3-bar stroke (-28 mm to +33 mm about neutral)

motor:                          # candidate high-speed motor (paper 4.5.2: high speed + spur gears)
  torque_constant: 0.1 N*m/A
  max_current: 25 A             # 2.5 N*m / 0.1 N*m/A
  rotor_inertia: 1.5e-5 kg*m^2
  max_voltage: 270 V            # HVDC bus
  peak_torque: 2.5 N*m          # 28 kN * 5 mm / (2 pi * 0.9) / 12 = 2.06 N*m, plus margin
  nominal_torque: 0.9 N*m
  max_speed: 12000 rpm          # 70 mm/s / 5 mm * 12 * 60 = 10 080 rpm, plus margin
  winding_resistance: 0.5 ohm
  mass: 2.2 kg
  insulation_class: F           # IEC 60085, 155 degC: the winding mean is held to 145 degC (IEC 60034-1)

transmission:
  screw_pitch: 5 mm             # the paper's default lead (4.5.1)
  reducer_ratio: 12             # two spur-gear stages (paper: up to 25:1)
  efficiency: 90 %
  preload: 0 N                  # non-preloaded, as the paper's fatigue illustration (4.4.2)
  rolling_static_load: 60 kN    # about 2x the max load against plastic deformation
  dynamic_load_rating: 30 kN    # catalogue C_a (ISO 3408-5); the life needs about 16 kN (check --deep)
  buckling_load: 50 kN          # rod buckling at full extension
  rod_end_area: 300 mm^2        # 28 kN over it gives 93 MPa
  rod_end_max_pressure: 150 MPa

screw:                          # the roller screw (paper section 2, rolling mechanism): whirling, d·n, buckling
  root_diameter: 20 mm          # a 25 mm roller screw of 5 mm lead
  nominal_diameter: 25 mm
  free_length: 300 mm           # thrust bearing to nut at full extension (70 mm stroke in a ~350 mm body)
  end_fixity: fixed-pinned      # angular-contact pair at the motor end, nut guided in the tube
  column_fixity: pinned-pinned  # the column between the two rod ends
  yield_strength: 800 MPa       # 42CrMo4, quenched and tempered
  max_dn: 160000 mm*rpm         # a usual recirculation limit of the catalogues
  buckling_safety_factor: 1.5    # the factor of safety on limit loads (CS 25.303)
  # speed_factor 80 %: the catalogues' default
rod_end:                        # spherical plain bearing with a PTFE liner (ISO 12240-1)
  ball_diameter: 30 mm
  friction_coefficient: 0.1     # PTFE liners: 0.05-0.15
  heat_capacity: 80 J/K         # the 30 mm ball (0.11 kg, 51 J/K) and its race
  max_temperature: 163 degC     # PTFE-lined bearings' rating (AS81820: 325 degF)
  wear_rate: 1e-15 m^3/(N*m)    # a PTFE fabric liner (1e-16 to 1e-15; emaspec takes values from 1e-15)
  wear_allowance: 1 mm          # free play the rod end may gain by wear over the life
  # the transient swing: the 45 deg hinge range; the ambient: thermal.ambient_temperature
housing:                        # the body tube at the rod-end attachment
  section_area: 864 mm^2        # aluminium tube 60 mm x 50 mm
  section_modulus: 10980 mm^3   # pi (D^4 - d^4) / (32 D)
  yield_strength: 390 MPa       # 7075-T7351
  safety_factor: 1.5
  sn_range: 120 MPa             # Basquin curve of the alloy's notched detail: 120 MPa range at 10^6 cycles
  sn_cycles: 1000000
  sn_slope: 5
power_electronics:
  breakdown_voltage: 600 V      # the 600 V class usual on a 270 V HVDC bus
  bus_overshoot: 20 %           # commutation spikes and regenerated energy
  current_rating: 50 A          # twice the drive's 25 A limit
  switching_frequency: 16 kHz
  pole_pairs: 4                 # 10 080 rpm: 672 Hz electrical
  threshold_voltage: 1 V        # a 600 V / 50 A IGBT: V_CE0
  on_resistance: 10 mohm        # and its slope
  switching_energy: 2 mJ        # E_on + E_off at 50 A, 270 V
  foster_resistances: [0.05 K/W, 0.25 K/W, 0.4 K/W]   # junction to coolant, the datasheet's Z_th fit
  foster_time_constants: [2 ms, 50 ms, 0.5 s]
  # thermal cycling: CIPS 2008 (the default), heating time half the equivalent sine's period,
  # coolant thermal.ambient_temperature

thermal:
  model: two_body               # paper eq 22
  time_constant: 15 min         # paper 4.6.1: generally 10-20 min
  k_R: 0.5                      # paper 4.6.2 studies k_R in [1/4, 1]
  k_C: 0.25                     # and k_C in [1/4, 1/2]
  rest_share: 50 %              # on-ground preparation, paper 4.6.2
  ambient_temperature: 70 degC  # hot-day operating temperature outside the pressurised zone
  resistance: 2.5 K/W           # winding to ambient: 0.9 N*m nominal = 9 A, 40.5 W, 101 K rise (class F)
  transient_duration: 20 s      # the most severe transient: the stall load driven from rest (a jammed neighbour surface)

endurance:
  life_flights: 20000
  flight_duration: 75 min        # the mission's typical flight (the synthetic one lasts 4485 s)
  fatigue: {j: 3, k: 1}         # rolling fatigue, paper eq 17
  wear: {j: 1, k: 1}            # wear, paper eq 17

kinematics:
  three_bar:                    # the 3-bar mechanism of paper fig 15
    hinge_range: [-25 deg, 20 deg]
    arm: 80 mm                  # R = |CB|
    arm_angle: 90 deg           # CB points up at zero deflection
    actuator_pivot: [-350 mm, 40 mm]

load:                           # T = q (k_c + k_alpha alpha + k_beta beta), paper eq 12
  phases:
    # k_beta sized so that cruise at q = 10 kPa, 20 deg deflection gives about 1.9 kN*m, under max_load
    # taxi and take-off: slats and flaps out (paper 4.2.2); on the ground q is tiny, the moment too
    - {name: taxi, k_c: 0.03 N*m/Pa, k_alpha: -0.15 N*m/Pa/rad, k_beta: -0.75 N*m/Pa/rad}
    - {name: take-off, k_c: 0.03 N*m/Pa, k_alpha: -0.15 N*m/Pa/rad, k_beta: -0.75 N*m/Pa/rad}
    - {name: climb, k_c: 0.02 N*m/Pa, k_alpha: -0.10 N*m/Pa/rad, k_beta: -0.62 N*m/Pa/rad}
    # cruise: k_beta = f(q) (paper fig 12), its magnitude falling with q (the surface twists)
    - name: cruise
      k_c: 0.02 N*m/Pa
      k_alpha: -0.10 N*m/Pa/rad
      k_beta_table: [[5 kPa, -0.64 N*m/Pa/rad], [10 kPa, -0.60 N*m/Pa/rad], [15 kPa, -0.55 N*m/Pa/rad]]
    - {name: descent, k_c: 0.02 N*m/Pa, k_alpha: -0.10 N*m/Pa/rad, k_beta: -0.62 N*m/Pa/rad}
    # approach: flaps partly out, between the clean descent and the landing configuration
    - {name: approach, k_c: 0.025 N*m/Pa, k_alpha: -0.12 N*m/Pa/rad, k_beta: -0.70 N*m/Pa/rad}
    - {name: landing, k_c: 0.03 N*m/Pa, k_alpha: -0.15 N*m/Pa/rad, k_beta: -0.78 N*m/Pa/rad}

mission:
  profiles:
    # made by: emaspec synth specs/aileron.yaml -o specs/profiles/aileron-flight.csv.gz
    # (seed 1, 10 Hz: a deterministic 75 min synthetic flight, see emaspec/profile/synth.py)
    - id: nominal-flight
      file: profiles/aileron-flight.csv.gz
      count: 20000                # flights over the life (endurance.life_flights)
      at: hinge
      columns: {time: t, position: beta, load: moment, q: q, alpha: alpha, phase: phase}
      units: {time: s, position: deg, load: N*m, q: Pa, alpha: deg}
      adapt: {dynamics: true, load_model: false}
  equivalents:
    damage_share: 90 %          # emaspec's default (the paper gives no share): the band the sine is fitted to
    sine_frequency: 0.45 Hz     # paper 4.4.2
    sine_load_share: 50 %       # 1/2 F_max, paper 4.4.2
    step_phase: cruise          # paper 4.6.2: a stall step of cruise duration
