"""The power electronics' transient and gradual limits (paper section 2).

Pure functions, SI units. The paper: "for transient, the modules safe operating area is defined by
its breakdown voltage and current/thermic limit. Then gradual degradation depends on thermo-
mechanical cycling [...] The switching frequency is a design parameter which can become critical
for high-speed motor design."

- DC bus: the peak voltage the switches block is the bus voltage plus its overshoot (the
  commutation spike L di/dt on the stray inductance, regenerated energy): U_pk = U_bus (1 + o) [V].
- Phase current: the motor's torque equation T = K_m I (paper eq 2's torque balance, the current
  limit I_max), so the peak phase current for the largest torque is I = T / K_m [A].
- Electrical frequency: a motor of p pole pairs turning at omega [rad/s] is fed at
  f_e = p omega / (2 pi) [Hz]; a PWM drive needs f_sw / f_e well above 1 (the current loop and
  the harmonics of a sine synthesised from f_sw / f_e pulses a period).
- Junction temperature: losses P(t) [W] through the module's Foster network (the datasheet's
  Z_th(t) = sum R_i (1 - exp(-t / tau_i))), each cell integrated exactly for losses held over a
  step (ZOH): T_i[k+1] = T_i[k] e^(-dt/tau_i) + R_i P_k (1 - e^(-dt/tau_i)); T_j = T_ref + sum T_i.
- Lifetime: LESIT (Held, Jacob, Nicoletti, Scacco, Poech, "Fast power cycling test for IGBT modules
  in traction application", PEDS 1997): N_f = A dT^alpha exp(E_a / (k_B T_m)), A = 302 500,
  alpha = -5.039, E_a = 9.89e-20 J, T_m the mean junction temperature [K]; and CIPS 2008
  (Bayerer, Herrmann, Licht, Lutz, Feller, "Model for power cycling lifetime of IGBT modules -
  various factors influencing lifetime", CIPS 2008): N_f = K dT^b1 exp(b2 / T_jmin) t_on^b3
  I^b4 V^b5 D^b6 with K = 9.30e14, b1 = -4.416, b2 = 1285 K, b3 = -0.463, b4 = -0.716,
  b5 = -0.761, b6 = -0.5 (I the current per bond wire [A], V the voltage class / 100 [V], D the
  bond-wire diameter [um], t_on the heating time [s]); and Coffin-Manson N_f = A dT^-n.
  Palmgren-Miner sums the cycles: D = sum n_i / N_f,i.
"""

from __future__ import annotations

import math

import numpy as np

BOLTZMANN = 1.380649e-23  # [J/K]
LESIT = {"A": 302500.0, "alpha": -5.039, "Ea": 9.89e-20}
CIPS08 = {"K": 9.30e14, "b1": -4.416, "b2": 1285.0, "b3": -0.463, "b4": -0.716, "b5": -0.761, "b6": -0.5}
# [s] the heating times a streamed mission's cycles take CIPS 2008 at: its fit's upper edge holds longer ones
# (emaspec.physics.junction's docstring says why)
CIPS_HEATING = (0.0, 15.0)


def bus_peak_voltage(bus_voltage: float, overshoot: float) -> float:
    """U_pk [V] = U_bus (1 + o): the DC-bus voltage [V] with its overshoot o [-] (a share of U_bus)."""
    if bus_voltage <= 0 or overshoot < 0:
        raise ValueError("a bus voltage is positive and its overshoot non-negative")
    return bus_voltage * (1.0 + overshoot)


def phase_current(torque: float, torque_constant: float) -> float:
    """I [A] = |T| / K_m: the phase current for the motor torque T [N*m] (paper eq 2), K_m [N*m/A]."""
    if torque_constant <= 0:
        raise ValueError(f"a torque constant is positive, got {torque_constant}")
    return abs(torque) / torque_constant


def electrical_frequency(pole_pairs: int, speed: float) -> float:
    """f_e [Hz] = p |omega| / (2 pi): the electrical frequency of p pole pairs at the motor speed omega [rad/s]."""
    if pole_pairs < 1:
        raise ValueError(f"a motor has at least one pole pair, got {pole_pairs}")
    return pole_pairs * abs(speed) / (2.0 * math.pi)


def junction_temperature(losses, dt: float, resistances, time_constants, reference: float = 0.0) -> np.ndarray:
    """T_j [K]: the junction temperature over the losses P [W] sampled every dt [s], through a Foster network.

    Notes: cells R_i [K/W], tau_i [s]; exact for losses held over each step (ZOH), from rest at
    ``reference`` [K] (the case or coolant temperature). T_j[k] is the temperature at the end of step k.
    """
    p = np.asarray(losses, dtype=float)
    r, tau = np.asarray(resistances, dtype=float), np.asarray(time_constants, dtype=float)
    if dt <= 0 or r.shape != tau.shape or np.any(r <= 0) or np.any(tau <= 0):
        raise ValueError("a Foster network takes positive R_i and tau_i in pairs, and a positive step")
    decay = np.exp(-dt / tau)
    state = np.zeros_like(r)
    out = np.empty(p.size)
    for k, pk in enumerate(p):
        state = state * decay + r * pk * (1.0 - decay)
        out[k] = reference + state.sum()
    return out


def lesit_cycles(swing: float, mean_temperature: float) -> float:
    """N_f [-] = A dT^alpha exp(E_a / (k_B T_m)) (LESIT, Held et al. 1997); dT [K], T_m [K]."""
    if swing <= 0:
        return math.inf
    c = LESIT
    return c["A"] * swing ** c["alpha"] * math.exp(c["Ea"] / (BOLTZMANN * mean_temperature))


def cips08_cycles(
    swing: float,
    min_temperature: float,
    heating_time: float,
    wire_current: float = 10.0,
    voltage_class: float = 600.0,
    wire_diameter: float = 300e-6,
) -> float:
    """N_f [-] (CIPS 2008, Bayerer et al.): dT [K], T_jmin [K], t_on [s], I per wire [A], V class [V], D [m].

    Notes: the published fit takes V as the voltage class / 100 and D in um; defaults are the
    paper's reference test (10 A a wire, 600 V, 300 um). Valid for dT 45-150 K, t_on 1-15 s.
    """
    if swing <= 0:
        return math.inf
    c = CIPS08
    return (
        c["K"]
        * swing ** c["b1"]
        * math.exp(c["b2"] / min_temperature)
        * heating_time ** c["b3"]
        * wire_current ** c["b4"]
        * (voltage_class / 100.0) ** c["b5"]
        * (wire_diameter * 1e6) ** c["b6"]
    )


def coffin_manson_cycles(swing: float, coefficient: float, exponent: float) -> float:
    """N_f [-] = A dT^-n (Coffin-Manson): dT [K], A [-] (cycles at 1 K), n [-]."""
    if swing <= 0:
        return math.inf
    return coefficient * swing ** (-exponent)


def switch_losses(
    current: float,
    threshold_voltage: float = 0.0,
    on_resistance: float = 0.0,
    switching_frequency: float = 0.0,
    switching_energy: float = 0.0,
    reference_current: float = 1.0,
) -> float:
    """P [W] = V_0 |I| + r I^2 + f_sw E_sw |I| / I_ref: one switch carrying the current I [A] (conduction + switching).

    Notes: the conduction model of IGBT/diode datasheets (V_0 [V], r [ohm]); the switching energy E_sw [J]
    at the reference current I_ref [A], taken linear in the current (the datasheets' E(I) near its rating).
    A switch carrying I all the time: a held load's (stall), the most severe case of the bridge.
    """
    i = abs(current)
    switching = switching_frequency * switching_energy * i / reference_current if switching_energy else 0.0
    return threshold_voltage * i + on_resistance * i * i + switching


def foster_impedance(resistances, time_constants, t: float) -> float:
    """Z_th(t) [K/W] = sum R_i (1 - exp(-t / tau_i)): the step response of a Foster network at t [s]."""
    return float(sum(r * (1.0 - math.exp(-t / tau)) for r, tau in zip(resistances, time_constants, strict=True)))
