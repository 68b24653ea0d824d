"""The rod end, a spherical plain bearing (ISO 12240-1), as a sliding mechanism (paper section 2).

Pure functions, SI units. The paper: a maximum contact pressure (plastic deformation), "then
critical transient temperature obtained for a given energy to be dissipated due to friction",
gradual "wear leading to unacceptable free play", and the parasitic "friction and the induced
flexural torque on housing".

- Friction torque: the sliding contact on the ball of diameter d_k carries the load F; Coulomb
  friction mu F acts at the ball's radius, M = mu F d_k / 2 [N*m] (ISO 12240-1 annex and the
  SKF/ INA plain-bearing catalogues' "frictional moment M = mu F d_k / 2"). It is the moment
  the rod end's rotation puts into the rod and the housing: the flexural torque on the housing.
- Friction energy of a swing of angle theta: the ball slides theta d_k / 2 under mu F, so
  E = M theta [J]; dissipated faster than it conducts away (a transient), it heats the bearing's
  thermal mass C [J/K] adiabatically: Delta T = E / C [K] (an upper bound: no heat leaves).
- Wear: Archard's law (Archard 1953), the wear depth h = k p s with k the specific wear rate
  [m^2/N = m^3/(N*m)], p = F / (d_k B) the mean pressure on the projected area [Pa], s the sliding
  distance [m]; the free play grows by about the wear depth (the ball moves by h in its race).
"""

from __future__ import annotations

import math


def friction_torque(load: float, friction_coefficient: float, ball_diameter: float) -> float:
    """M [N*m] = mu |F| d_k / 2: the rod end's friction torque under the load F [N], ball diameter d_k [m]."""
    if not (friction_coefficient >= 0 and ball_diameter > 0):
        raise ValueError("a rod end takes mu >= 0 and a positive ball diameter")
    return friction_coefficient * abs(load) * ball_diameter / 2.0


def friction_energy(torque: float, swing: float) -> float:
    """E [J] = M |theta|: the energy of a swing of angle theta [rad] under the friction torque M [N*m]."""
    return abs(torque) * abs(swing)


def adiabatic_rise(energy: float, heat_capacity: float) -> float:
    """Delta T [K] = E / C: the temperature rise of a thermal mass C [J/K] taking E [J] with no heat leaving."""
    if heat_capacity <= 0:
        raise ValueError(f"a heat capacity is positive, got {heat_capacity}")
    return energy / heat_capacity


def sliding_distance(swing: float, ball_diameter: float) -> float:
    """s [m] = |theta| d_k / 2: the distance the ball slides over a rotation theta [rad]."""
    return abs(swing) * ball_diameter / 2.0


def archard_wear(specific_wear_rate: float, pressure: float, distance: float) -> float:
    """h [m] = k p s: Archard's wear depth, k [m^2/N], mean pressure p [Pa], sliding distance s [m]."""
    if specific_wear_rate < 0 or pressure < 0 or distance < 0:
        raise ValueError("Archard's law takes k, p and s non-negative")
    return specific_wear_rate * pressure * distance


def sliding_wear_rate_limit(allowance: float, pressure: float, distance: float) -> float:
    """k_max [m^2/N] = h_allowed / (p s): the largest specific wear rate that keeps the wear under its allowance."""
    if pressure <= 0 or distance <= 0:
        return math.inf
    return allowance / (pressure * distance)
