"""The rolling screw's speed and column limits (paper section 2, rolling mechanism): whirling, d·n, buckling.

Pure functions, SI units. The paper lists, for a rolling mechanism, the transient maximum static
load "linked to plastic deformation or buckling" and the "maximum reachable speed linked either to
stability/vibration or centrifugal/inertial induced forces": the screw's first bending (whirling)
mode and the nut's recirculation speed limit (the d·n product of catalogues).

Whirling (critical speed), derived from Euler-Bernoulli beam theory: a uniform shaft of bending
stiffness E I and mass per length rho A, length L, has the natural frequencies of its free
transverse vibration (E I w'''' + rho A w_tt = 0, separated as w = W(x) sin(omega t))

    omega_1 = lambda_1^2 / L^2 sqrt(E I / (rho A))                         [rad/s]

where lambda_1 is the first root of the end conditions' frequency equation: pinned-pinned
sin(lambda) = 0 -> pi; fixed-pinned tan(lambda) = tanh(lambda) -> 3.9266; fixed-fixed
cos(lambda) cosh(lambda) = 1 -> 4.7300; fixed-free cos(lambda) cosh(lambda) = -1 -> 1.8751
(Timoshenko, Young, Weaver, "Vibration problems in engineering", 5th ed., 1990, section 5.3).
A shaft turning at that angular speed whirls (Jeffcott/Rankine: the whirling speed of a
non-gyroscopic shaft is its bending natural frequency). For a solid round section of the root
diameter d_r, I / A = d_r^2 / 16, so sqrt(E I / (rho A)) = (d_r / 4) sqrt(E / rho).

Catalogue form (THK, NSK, Bosch Rexroth ball-screw catalogues; ISO 3408-5 gives the load ratings,
the manufacturers the speed form): n_p = f d_r / L^2 10^7 [rpm], d_r and L in mm, with
f = 3.4, 9.7, 15.1, 21.9 for fixed-free, pinned-pinned, fixed-pinned, fixed-fixed. That is the
derivation above with E = 206 GPa, rho = 7850 kg/m^3 AND a factor 0.8 (the catalogues' permissible
speed, 80 % of the critical one): 60/(2 pi) pi^2 (1/4) sqrt(206e9/7850) 1e-4 * 0.8 = 9.66 -> "9.7".
``catalogue_permissible_speed`` is that form; tests hold it to the derivation. emaspec computes the
critical speed from the physics (any E, rho) and applies the stated speed factor once.

Buckling: Euler's load of a column of effective length K L (K: 1 pinned-pinned, 0.7 fixed-pinned,
0.5 fixed-fixed, 2 fixed-free; the theoretical 0.699 of fixed-pinned from tan(kL) = kL),

    P_E = pi^2 E I / (K L)^2,   I = pi d_r^4 / 64                          [N]

valid while the critical stress P_E / A stays under half the yield strength; shorter columns
(slenderness K L / r under the transition sqrt(2 pi^2 E / sigma_y), r = d_r / 4 the radius of
gyration) fail by Johnson's parabola

    P_J = A (sigma_y - (sigma_y K L / (2 pi r))^2 / E)                    [N]

(J. B. Johnson 1893; Shigley's Mechanical Engineering Design, 10th ed., eq 4-43 and 4-44),
tangent to Euler's at the transition, equal to the yield load A sigma_y at zero length.
Catalogue form: P = m d_r^4 / L^2 10^4 [N] (mm), m = 1.3, 5.1, 10.2, 20.3 with a factor 0.5,
i.e. Euler with E = 206 GPa; it is 2 % above the derivation (5.1 against 4.99 pinned-pinned, the
catalogues round up and some take E = 210 GPa): the physics wins, with the stated E.
"""

from __future__ import annotations

import math

RPM = 2.0 * math.pi / 60.0  # [rad/s] per rpm: the catalogues' and datasheets' speed unit

# the end conditions of the screw (whirling: its bearings; buckling: the column's two ends)
FIXITIES = ("fixed-free", "pinned-pinned", "fixed-pinned", "fixed-fixed")
# effective-length factor K of a column for each end condition (Euler); fixed-pinned 0.699 from tan(kL) = kL
EFFECTIVE_LENGTH = {"fixed-free": 2.0, "pinned-pinned": 1.0, "fixed-pinned": 0.6992, "fixed-fixed": 0.5}
# catalogue coefficients (THK ball-screw catalogue, "permissible rotational speed" and "permissible axial load")
CATALOGUE_SPEED = {"fixed-free": 3.4, "pinned-pinned": 9.7, "fixed-pinned": 15.1, "fixed-fixed": 21.9}
CATALOGUE_BUCKLING = {"fixed-free": 1.3, "pinned-pinned": 5.1, "fixed-pinned": 10.2, "fixed-fixed": 20.3}


def _check(**values: float) -> None:
    for name, v in values.items():
        if not (v > 0 and math.isfinite(v)):
            raise ValueError(f"{name} must be positive and finite, got {v}")


def first_mode_root(fixity: str) -> float:
    """lambda_1 [-]: the first root of the beam's frequency equation for ``fixity`` (Timoshenko 5.3).

    Solved by bisection on the characteristic equation, so that the value is the physics', not a
    copied table: pinned-pinned sin = 0, fixed-pinned tan = tanh, fixed-fixed cos cosh = 1,
    fixed-free cos cosh = -1.
    """
    equations = {
        "pinned-pinned": (lambda x: math.sin(x), 3.0, 3.3),
        "fixed-pinned": (lambda x: math.sin(x) * math.cosh(x) - math.cos(x) * math.sinh(x), 3.5, 4.2),
        "fixed-fixed": (lambda x: math.cos(x) * math.cosh(x) - 1.0, 4.5, 5.0),
        "fixed-free": (lambda x: math.cos(x) * math.cosh(x) + 1.0, 1.5, 2.2),
    }
    if fixity not in equations:
        raise ValueError(f"unknown end fixity {fixity!r}; one of {', '.join(FIXITIES)}")
    f, lo, hi = equations[fixity]
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if (f(lo) > 0) == (f(mid) > 0):
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def critical_speed(root_diameter: float, length: float, fixity: str, youngs_modulus: float, density: float) -> float:
    """omega_cr [rad/s]: the screw's first whirling speed, a solid shaft of root diameter d_r [m], free length L [m].

    Notes: omega_cr = lambda_1^2 / L^2 (d_r / 4) sqrt(E / rho) (Euler-Bernoulli, module docstring);
    E [Pa], rho [kg/m^3].
    """
    _check(root_diameter=root_diameter, length=length, youngs_modulus=youngs_modulus, density=density)
    lam = first_mode_root(fixity)
    return lam**2 / length**2 * (root_diameter / 4.0) * math.sqrt(youngs_modulus / density)


def catalogue_permissible_speed(root_diameter: float, length: float, fixity: str) -> float:
    """n_p [rad/s]: the catalogues' permissible speed f d_r / L^2 10^7 rpm (d_r, L in mm; 80 % of critical).

    References: THK ball-screw catalogue, "Permissible rotational speed"; steel, E = 206 GPa.
    """
    _check(root_diameter=root_diameter, length=length)
    rpm = CATALOGUE_SPEED[fixity] * (root_diameter * 1e3) / (length * 1e3) ** 2 * 1e7
    return rpm * RPM


def dn_product(nominal_diameter: float, speed: float) -> float:
    """d n [m*rad/s]: the nut's recirculation speed figure, nominal (pitch-circle) diameter [m] times speed [rad/s].

    Notes: catalogues state it in mm*rpm (e.g. 160 000 for a ball nut); 1 mm*rpm = 1.047e-4 m*rad/s.
    """
    _check(nominal_diameter=nominal_diameter)
    return nominal_diameter * abs(speed)


def screw_speed(output_speed: float, lead: float) -> float:
    """omega_s [rad/s]: the screw's speed for the output speed V [m/s] and the lead p [m/rev]: 2 pi V / p."""
    _check(lead=lead)
    return 2.0 * math.pi * abs(output_speed) / lead


def euler_load(root_diameter: float, length: float, fixity: str, youngs_modulus: float) -> float:
    """P_E [N] = pi^2 E I / (K L)^2, I = pi d_r^4 / 64 (Euler; Shigley eq 4-43), d_r and L [m], E [Pa]."""
    _check(root_diameter=root_diameter, length=length, youngs_modulus=youngs_modulus)
    inertia = math.pi * root_diameter**4 / 64.0
    return math.pi**2 * youngs_modulus * inertia / (EFFECTIVE_LENGTH[fixity] * length) ** 2


def slenderness(root_diameter: float, length: float, fixity: str) -> float:
    """K L / r [-]: the column's slenderness, r = d_r / 4 the radius of gyration of a solid round section."""
    _check(root_diameter=root_diameter, length=length)
    return EFFECTIVE_LENGTH[fixity] * length / (root_diameter / 4.0)


def transition_slenderness(youngs_modulus: float, yield_strength: float) -> float:
    """(K L / r)_1 [-] = sqrt(2 pi^2 E / sigma_y): under it Johnson's parabola applies (Shigley eq 4-45)."""
    _check(youngs_modulus=youngs_modulus, yield_strength=yield_strength)
    return math.sqrt(2.0 * math.pi**2 * youngs_modulus / yield_strength)


def johnson_load(
    root_diameter: float, length: float, fixity: str, youngs_modulus: float, yield_strength: float
) -> float:
    """P_J [N] = A (sigma_y - (sigma_y s / (2 pi))^2 / E), s = K L / r (Johnson; Shigley eq 4-44)."""
    _check(yield_strength=yield_strength)
    area = math.pi * root_diameter**2 / 4.0
    s = slenderness(root_diameter, length, fixity)
    return area * (yield_strength - (yield_strength * s / (2.0 * math.pi)) ** 2 / youngs_modulus)


def buckling_load(
    root_diameter: float, length: float, fixity: str, youngs_modulus: float, yield_strength: float | None
) -> tuple[float, str]:
    """(P_cr [N], "Euler" or "Johnson"): the column's buckling load and the formula that applied.

    Notes: Johnson where the slenderness is under the transition (needs the yield strength
    sigma_y [Pa]); Euler otherwise, and wherever sigma_y is not known (then said so by the caller).
    """
    euler = euler_load(root_diameter, length, fixity, youngs_modulus)
    if yield_strength is None:
        return euler, "Euler"
    if slenderness(root_diameter, length, fixity) < transition_slenderness(youngs_modulus, yield_strength):
        return johnson_load(root_diameter, length, fixity, youngs_modulus, yield_strength), "Johnson"
    return euler, "Euler"


def catalogue_buckling_load(root_diameter: float, length: float, fixity: str) -> float:
    """P [N] = m d_r^4 / L^2 10^4 (d_r, L in mm): the catalogues' permissible axial load (Euler / 2, E 206 GPa)."""
    _check(root_diameter=root_diameter, length=length)
    return CATALOGUE_BUCKLING[fixity] * (root_diameter * 1e3) ** 4 / (length * 1e3) ** 2 * 1e4
