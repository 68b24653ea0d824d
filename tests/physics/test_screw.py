"""Screw whirling speed and column buckling (emaspec.physics.screw) against hand calculations.

References: the beam roots lambda_1 of Blevins, "Formulas for natural frequency and mode shape"
(1979), table 8-1 (1.87510, 3.14159, 3.92660, 4.73004); the THK ball-screw catalogue's
coefficients; hand arithmetic written out beside each figure; Shigley (10th ed.) eq 4-43 to 4-46.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from emaspec.physics import screw

STEEL_E, STEEL_RHO = 206e9, 7850.0  # [Pa], [kg/m^3] the catalogues' steel


@pytest.mark.parametrize(
    ("fixity", "root"),
    [("fixed-free", 1.87510), ("pinned-pinned", 3.14159), ("fixed-pinned", 3.92660), ("fixed-fixed", 4.73004)],
)
def test_first_mode_roots_are_blevins_table(fixity, root):
    # tolerance: Blevins prints 6 significant digits
    assert screw.first_mode_root(fixity) == pytest.approx(root, abs=6e-6)


def test_critical_speed_by_hand():
    # d_r 20 mm, L 1 m, pinned-pinned, steel: omega = pi^2 / 1^2 * (0.020 / 4) * sqrt(206e9 / 7850)
    # = 9.869604 * 0.005 * 5122.698 = 252.80 rad/s (2414 rpm); tolerance: 5 digits of the hand figures
    w = screw.critical_speed(0.020, 1.0, "pinned-pinned", STEEL_E, STEEL_RHO)
    assert w == pytest.approx(252.80, rel=5e-5)


def test_critical_speed_against_a_finite_difference_beam():
    # independent: the lowest eigenvalue of a finite-difference pinned-pinned beam (w'''' = k^4 w,
    # 400 nodes, O(h^2)), then omega = k^2 sqrt(EI/(rho A)); tolerance 1e-4 for h = L/401
    n, length, d = 400, 1.0, 0.020
    h = length / (n + 1)
    second = (np.diag(-2.0 * np.ones(n)) + np.diag(np.ones(n - 1), 1) + np.diag(np.ones(n - 1), -1)) / h**2
    k4 = np.linalg.eigvalsh(second @ second).min()  # pinned ends: w = w'' = 0, D4 = D2 D2
    omega = math.sqrt(k4) * (d / 4) * math.sqrt(STEEL_E / STEEL_RHO)
    assert screw.critical_speed(d, length, "pinned-pinned", STEEL_E, STEEL_RHO) == pytest.approx(omega, rel=1e-4)


@pytest.mark.parametrize("fixity", screw.FIXITIES)
def test_catalogue_speed_is_80_percent_of_the_derivation(fixity):
    # the catalogue's f (3.4, 9.7, 15.1, 21.9) is 0.8 lambda^2 ... with steel; tolerance 1.5 %:
    # the catalogue prints 2-3 digits (3.4 for 3.44)
    d, length = 0.025, 0.8
    derived = 0.8 * screw.critical_speed(d, length, fixity, STEEL_E, STEEL_RHO)
    assert screw.catalogue_permissible_speed(d, length, fixity) == pytest.approx(derived, rel=0.015)


def test_euler_by_hand():
    # d_r 20 mm, L 1 m, pinned: I = pi 0.02^4 / 64 = 7.85398e-9 m^4; P = pi^2 206e9 I = 15 968 N
    # tolerance: 4 digits of the hand figures
    assert screw.euler_load(0.020, 1.0, "pinned-pinned", STEEL_E) == pytest.approx(15968, rel=2e-4)
    # fixed-free: K = 2, a quarter
    assert screw.euler_load(0.020, 1.0, "fixed-free", STEEL_E) == pytest.approx(15968 / 4, rel=2e-4)


@pytest.mark.parametrize("fixity", screw.FIXITIES)
def test_catalogue_buckling_is_half_of_euler(fixity):
    # catalogue m d^4/L^2 1e4 is Euler's load with a factor 0.5; the catalogue rounds up (5.1 for
    # 4.99): tolerance 5 % (fixed-free 1.3 for 1.247 is 4.2 %)
    d, length = 0.025, 0.8
    derived = 0.5 * screw.euler_load(d, length, fixity, STEEL_E)
    assert screw.catalogue_buckling_load(d, length, fixity) == pytest.approx(derived, rel=0.05)


def test_johnson_by_hand_on_a_short_column():
    # d_r 20 mm, L 0.1 m pinned, sigma_y 800 MPa: s = 0.1 / 0.005 = 20, transition sqrt(2 pi^2 206e9 / 800e6)
    # = 71.30 -> Johnson: A (sy - (sy s / 2 pi)^2 / E) = 3.14159e-4 (800e6 - 31.479e6) = 241 440 N
    p, formula = screw.buckling_load(0.020, 0.1, "pinned-pinned", STEEL_E, 800e6)
    assert formula == "Johnson"
    assert p == pytest.approx(241440, rel=2e-4)  # tolerance: 5 digits of the hand figures
    assert screw.transition_slenderness(STEEL_E, 800e6) == pytest.approx(71.30, rel=1e-4)


def test_johnson_meets_euler_at_the_transition():
    # Johnson's parabola is tangent to Euler's curve at the transition (Shigley 4-46): equal loads there
    e, sy, d = STEEL_E, 800e6, 0.020
    s1 = screw.transition_slenderness(e, sy)
    length = s1 * d / 4  # pinned: K = 1
    assert screw.johnson_load(d, length, "pinned-pinned", e, sy) == pytest.approx(
        screw.euler_load(d, length, "pinned-pinned", e), rel=1e-12
    )
    # at half the yield stress: P / A = sy / 2
    assert screw.euler_load(d, length, "pinned-pinned", e) / (math.pi * d**2 / 4) == pytest.approx(sy / 2)


def test_long_column_and_no_yield_strength_are_euler():
    assert screw.buckling_load(0.020, 1.0, "pinned-pinned", STEEL_E, 800e6)[1] == "Euler"
    assert screw.buckling_load(0.020, 0.1, "pinned-pinned", STEEL_E, None)[1] == "Euler"


def test_screw_speed_and_dn():
    # 70 mm/s on a 5 mm lead: 14 rev/s = 840 rpm = 87.96 rad/s; d·n of a 25 mm nut: 25 * 840 = 21 000 mm*rpm
    w = screw.screw_speed(0.070, 0.005)
    assert w == pytest.approx(14 * 2 * math.pi)
    mm_rpm = 1e-3 * 2 * math.pi / 60  # [m*rad/s]
    assert screw.dn_product(0.025, w) / mm_rpm == pytest.approx(21000)


def test_refuses_nonsense():
    with pytest.raises(ValueError):
        screw.critical_speed(0.0, 1.0, "pinned-pinned", STEEL_E, STEEL_RHO)
    with pytest.raises(ValueError):
        screw.first_mode_root("glued")
