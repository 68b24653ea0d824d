"""Rapid degradation of the mechanical parts (paper section 2): static load rating, buckling, rod-end pressure.

Pure functions, SI units. Each limit is a transient one: the largest load the actuator
sees, however briefly, must stay under it (unlike fatigue and wear, which accumulate).
"""

from __future__ import annotations


def contact_pressure(load: float, area: float) -> float:
    """p = |F| / A [Pa]: mean contact pressure of a rod end (sliding bearing) under F [N] on its projected area A [m^2].

    Notes: the projected area of a plain spherical bearing is its bore times its width;
    its rating is stated on that area (a mean pressure), which is why the spec gives both.
    """
    if area <= 0:
        raise ValueError(f"an area is positive, got {area}")
    return abs(load) / area


def margin(value: float, limit: float) -> float:
    """limit / value - 1 [-]: positive when ``value`` stays under ``limit`` (0.5: 50 % to spare)."""
    if value == 0:
        return float("inf")
    return limit / abs(value) - 1.0
