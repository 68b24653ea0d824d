"""The housing (static structure) under the transient load and the load spectrum (paper section 2).

Pure functions, SI units. The paper: the housing is "submitted to transient loading that should not
lead to a stress higher than yield strength. Then gradual degradation is linked to fatigue". The
stress in a stated section carries the axial load F and the bending moment M the rod end's friction
puts on it (its "induced flexural torque on housing", emaspec.physics.rod_end):

    sigma = F / A + M / Z                                                   [Pa]

the largest normal stress of a beam section under axial load and bending (superposition, linear
elasticity; Roark's Formulas for Stress and Strain, 8th ed., section 8.1). For a tube of outer and
inner diameters D, d: A = pi (D^2 - d^2) / 4, Z = pi (D^4 - d^4) / (32 D).

Fatigue: Basquin's S-N curve through a stated point (S_ref, N_ref) with slope m,
N(S) = N_ref (S_ref / S)^m (Basquin 1910; the form of EN 1993-1-9 and of MIL-HDBK-5 fits), and
Palmgren-Miner's linear damage D = sum n_i / N(S_i) (Miner 1945): failure expected at D = 1.
"""

from __future__ import annotations

import math

import numpy as np


def tube_section(outer_diameter: float, inner_diameter: float = 0.0) -> tuple[float, float]:
    """(A [m^2], Z [m^3]) of a round tube of outer D [m] and inner d [m] diameters (d = 0: a solid bar).

    Notes: A = pi (D^2 - d^2) / 4; Z = I / (D / 2) = pi (D^4 - d^4) / (32 D).
    """
    if not (outer_diameter > 0 and 0 <= inner_diameter < outer_diameter):
        raise ValueError(f"a tube takes 0 <= d < D, got D = {outer_diameter}, d = {inner_diameter}")
    area = math.pi * (outer_diameter**2 - inner_diameter**2) / 4.0
    modulus = math.pi * (outer_diameter**4 - inner_diameter**4) / (32.0 * outer_diameter)
    return area, modulus


def section_stress(force: float, moment: float, area: float, section_modulus: float) -> float:
    """sigma [Pa] = |F| / A + |M| / Z: the largest normal stress of the section, F [N], M [N*m], A [m^2], Z [m^3]."""
    if not (area > 0 and section_modulus > 0):
        raise ValueError(f"a section's area and modulus are positive, got {area}, {section_modulus}")
    return abs(force) / area + abs(moment) / section_modulus


def basquin_cycles(stress_range, reference_range: float, reference_cycles: float, slope: float):
    """N [-] = N_ref (S_ref / S)^m: cycles to failure at stress range S [Pa] (Basquin); inf at S = 0."""
    if not (reference_range > 0 and reference_cycles > 0 and slope > 0):
        raise ValueError("a Basquin curve takes a positive reference range, cycles and slope")
    s = np.asarray(stress_range, dtype=float)
    with np.errstate(divide="ignore"):
        return reference_cycles * (reference_range / np.abs(s)) ** slope


def miner_damage(cycles, stress_range, reference_range: float, reference_cycles: float, slope: float) -> float:
    """D [-] = sum n_i / N(S_i): Palmgren-Miner damage of n_i cycles [-] at ranges S_i [Pa] (Miner 1945)."""
    n = np.asarray(cycles, dtype=float)
    life = basquin_cycles(stress_range, reference_range, reference_cycles, slope)
    return float(np.sum(n / life))
