"""The electric motor behind its transmission (paper section 2, eq 2-3, 4.5, 4.6): torque, speed, losses.

Pure functions, SI units. Conventions: the output moves k per motor radian, k [m/rad]
= lead / (2 pi N) for a screw of lead [m/rev] behind a reducer of ratio N, k [rad/rad]
= 1/N for a rotary actuator (the output's own unit per motor radian).

Power flow. The motor drives the load through a transmission of efficiency eta: the
output power F V is eta times the motor's T w, and w = V / k, so T = F k / eta (the
motor torque a driving load needs) and F = T eta / k (the load a motor torque drives).
A load that back-drives the motor (aiding load) needs less, T = F k eta; sizing takes
the driving case, which needs the most torque. The rotor's own inertia J sits before
the losses: accelerating it alone takes T = J w' = J a / k (paper eq 2 with the load
torque neglected), so the output acceleration a torque gives is T k / J.

Copper losses (paper section 2: "Joule losses"; eq 2-3 in their DC-equivalent form
U = R I + K_m w, T = K_m I). The winding resistance R is the phase-to-phase (line-to-line)
resistance R_ll of a wye winding: with a trapezoidal (brushless DC) drive two phases
conduct the current I in series, so P_J = R_ll I^2 exactly, I = T / K_m. With a
sinusoidal drive whose K_m is quoted per RMS line current, P_J = 3 R_ph I^2 =
1.5 R_ll I^2: R_ll I^2 is then 4/3 of it, on the safe side.
"""

from __future__ import annotations

import math

# IEC 60085 thermal classes [degC] and the hot-spot allowance [K] IEC 60034-1 leaves
# between the class and the winding's mean temperature (measured by resistance, which is
# what a lumped thermal model computes): 40 degC ambient + the allowed rise (table 7:
# B 80 K, F 105 K, H 125 K) + the allowance is the class temperature.
INSULATION_CLASSES = {"B": (130.0, 10.0), "F": (155.0, 10.0), "H": (180.0, 15.0)}
ZERO_CELSIUS = 273.15  # [K]


def output_per_motor_radian(lead: float | None, ratio: float, rotary: bool) -> float:
    """k [m/rad or rad/rad]: lead [m/rev] / (2 pi N) for a screw, 1 / N for a rotary actuator."""
    if ratio <= 0:
        raise ValueError(f"a reducer ratio is positive, got {ratio}")
    if rotary:
        return 1.0 / ratio
    if lead is None or lead <= 0:
        raise ValueError("a linear actuator needs a positive screw lead")
    return lead / (2.0 * math.pi * ratio)


def motor_torque(load: float, k: float, efficiency: float = 1.0) -> float:
    """T = |F| k / eta [N*m]: the motor torque that drives the output load F [N or N*m] (module docstring)."""
    return abs(load) * k / efficiency


def driven_load(torque: float, k: float, efficiency: float = 1.0) -> float:
    """F = T eta / k [N or N*m]: the output load a motor torque T [N*m] drives."""
    return torque * efficiency / k


def output_speed(motor_speed: float, k: float) -> float:
    """V = w k [m/s or rad/s] at the output for the motor speed w [rad/s]."""
    return motor_speed * k


def output_acceleration(torque: float, inertia: float, k: float) -> float:
    """a = T k / J [m/s^2 or rad/s^2]: the rotor of inertia J [kg*m^2] alone accelerated by T [N*m] (eq 2).

    The load torque and the load's own inertia are neglected, as in paper eq 2: this is the
    most the motor can give, an upper bound.
    """
    return torque * k / inertia


def copper_losses(torque: float, torque_constant: float, resistance: float) -> float:
    """P_J = R_ll (T / K_m)^2 [W] for a torque T [N*m], K_m [N*m/A], R_ll [ohm] (module docstring)."""
    current = torque / torque_constant
    return resistance * current * current


def winding_temperature(ambient: float, thermal_resistance: float, losses: float) -> float:
    """T_w = T_amb + R_th P_J [K]: the steady winding temperature under losses P_J [W] through R_th [K/W].

    Notes: the one- and two-body models of fig 21 have the same steady state: at DC the
    capacities carry no heat, so T_1 = T_amb + (R_th1 + R_th2) P. Through time, the
    temperature rise is R_th times the losses passed through the normalised filter G(p),
    G(0) = 1 (eq 21, 22), which is how the filtered F^2 of the reduction becomes a temperature.
    """
    return ambient + thermal_resistance * losses


def insulation_limit(insulation_class: str) -> tuple[float, float, float]:
    """(class temperature [K], hot-spot allowance [K], winding mean limit [K]) of an IEC 60085 class."""
    celsius, allowance = INSULATION_CLASSES[insulation_class]
    return celsius + ZERO_CELSIUS, allowance, celsius - allowance + ZERO_CELSIUS
