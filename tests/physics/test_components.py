"""Housing, rod end and power electronics physics against hand calculations.

References: closed forms written out beside each figure (Roark 8th ed. for the section, Archard
1953 for wear, Held et al. 1997 for LESIT, Bayerer et al. CIPS 2008 for the power-cycling fit, the
first-order step response for a Foster cell); the exponentials were evaluated by hand to the digits
the tolerance allows.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from emaspec.physics import housing, rod_end
from emaspec.physics import power_electronics as pe


def test_tube_section_by_hand():
    # D 40 mm, d 30 mm: A = pi (1600 - 900) / 4 = 549.78 mm^2; Z = pi (2 560 000 - 810 000) / (32 * 40)
    # = 4295.15 mm^3; tolerance: 5 digits of the hand figures
    a, z = housing.tube_section(0.040, 0.030)
    assert a == pytest.approx(549.78e-6, rel=1e-5)
    assert z == pytest.approx(4295.15e-9, rel=1e-5)


def test_section_stress_by_hand():
    # 28 kN on 549.78 mm^2 is 50.93 MPa; 20 N*m over 4295.1 mm^3 is 4.657 MPa; sum 55.59 MPa
    a, z = housing.tube_section(0.040, 0.030)
    assert housing.section_stress(28e3, 20.0, a, z) == pytest.approx(55.59e6, rel=1e-4)


def test_basquin_and_miner_by_hand():
    # curve through (100 MPa, 2e6) of slope 3: at 200 MPa N = 2e6 / 8 = 2.5e5; 1e5 cycles there and
    # 1e6 at 100 MPa: D = 0.4 + 0.5 = 0.9 (exact arithmetic: tolerance 1e-12)
    assert housing.basquin_cycles(200e6, 100e6, 2e6, 3.0) == pytest.approx(2.5e5, rel=1e-12)
    d = housing.miner_damage([1e5, 1e6, 7.0], [200e6, 100e6, 0.0], 100e6, 2e6, 3.0)
    assert d == pytest.approx(0.9, rel=1e-12)  # a zero range does no damage


def test_rod_end_friction_heating_and_wear_by_hand():
    # mu 0.1, 28 kN, ball 30 mm: M = 0.1 * 28e3 * 0.015 = 42 N*m; a 45 deg swing: E = 42 * 0.7854 = 32.99 J;
    # 60 J/K: 0.5498 K. Archard: k 1e-15 m^2/N, p 100 MPa, s 1000 m: h = 1e-4 m (exact products)
    m = rod_end.friction_torque(28e3, 0.1, 0.030)
    assert m == pytest.approx(42.0, rel=1e-12)
    e = rod_end.friction_energy(m, math.radians(45))
    assert e == pytest.approx(32.987, rel=1e-4)
    assert rod_end.adiabatic_rise(e, 60.0) == pytest.approx(0.54978, rel=1e-4)
    assert rod_end.sliding_distance(math.radians(180), 0.030) == pytest.approx(math.pi * 0.015)
    assert rod_end.archard_wear(1e-15, 100e6, 1000.0) == pytest.approx(1e-4, rel=1e-12)
    assert rod_end.sliding_wear_rate_limit(1e-4, 100e6, 1000.0) == pytest.approx(1e-15, rel=1e-12)


def test_bus_current_and_frequency_by_hand():
    # 270 V + 20 %: 324 V; 2.06 N*m / 0.1 N*m/A = 20.6 A; 4 pole pairs at 12 000 rpm (1256.6 rad/s): 800 Hz
    assert pe.bus_peak_voltage(270.0, 0.2) == pytest.approx(324.0)
    assert pe.phase_current(2.06, 0.1) == pytest.approx(20.6)
    assert pe.electrical_frequency(4, 12000 * 2 * math.pi / 60) == pytest.approx(800.0)


def test_foster_network_against_its_step_response():
    # losses held at 100 W from rest: T_j(t) = T_ref + sum R_i P (1 - exp(-t / tau_i)), sampled at the step
    # ends; the ZOH recurrence is exact for held losses: tolerance 1e-12
    r, tau, dt = (0.05, 0.2), (0.01, 1.0), 0.005
    t = dt * np.arange(1, 401)
    got = pe.junction_temperature(np.full(400, 100.0), dt, r, tau, reference=350.0)
    want = 350.0 + sum(ri * 100.0 * (1 - np.exp(-t / ti)) for ri, ti in zip(r, tau, strict=True))
    np.testing.assert_allclose(got, want, rtol=1e-12)


def test_lesit_by_hand():
    # dT 50 K, T_m 353.15 K: 50^-5.039 = exp(-5.039 * 3.912023) = 2.7498e-9; E_a / (k_B T_m) = 20.2840,
    # exp = 6.4535e8; 302 500 * 2.7498e-9 * 6.4535e8 = 5.3561e5; tolerance 5e-4 (the hand exponentials' digits)
    assert pe.lesit_cycles(50.0, 353.15) == pytest.approx(5.3561e5, rel=5e-4)
    assert pe.lesit_cycles(0.0, 353.15) == math.inf


def test_cips08_by_hand():
    # dT 60 K, T_jmin 313.15 K, t_on 2 s, the reference 10 A / 600 V / 300 um: 9.30e14 * 60^-4.416
    # (1.3913e-8) * exp(1285 / 313.15) (60.546) * 2^-0.463 (0.72565) * 10^-0.716 (0.19231) * 6^-0.761
    # (0.25551) * 300^-0.5 (0.057735) = 1.6299e6; tolerance 1e-3 (5-digit factors, 7 of them)
    assert pe.cips08_cycles(60.0, 313.15, 2.0) == pytest.approx(1.6299e6, rel=1e-3)
    # steeper with the swing: twice the swing, 2^-4.416 = 0.0469 of the cycles
    assert pe.cips08_cycles(120.0, 313.15, 2.0) / pe.cips08_cycles(60.0, 313.15, 2.0) == pytest.approx(2**-4.416)


def test_coffin_manson_by_hand():
    # A 1e12, n 5: at 100 K, 1e12 / 1e10 = 100 cycles
    assert pe.coffin_manson_cycles(100.0, 1e12, 5.0) == pytest.approx(100.0)


def test_switch_losses_and_foster_impedance_by_hand():
    # 24 A through V_0 1 V, r 10 mOhm, 2 mJ at 50 A and 16 kHz: 24 + 5.76 + 16e3 * 2e-3 * 24 / 50 = 45.12 W
    assert pe.switch_losses(24.0, 1.0, 0.01, 16e3, 2e-3, 50.0) == pytest.approx(45.12, rel=1e-12)
    # Z_th(1 s) of (0.1 K/W, 10 ms) + (0.4 K/W, 1 s): 0.1 (1 - e^-100) + 0.4 (1 - e^-1) = 0.1 + 0.25285 = 0.35285
    assert pe.foster_impedance((0.1, 0.4), (0.01, 1.0), 1.0) == pytest.approx(0.35285, rel=2e-5)
    # and the network's junction temperature under held losses agrees with it
    t = pe.junction_temperature(np.full(1000, 10.0), 0.001, (0.1, 0.4), (0.01, 1.0))
    assert t[-1] == pytest.approx(10.0 * 0.35285, rel=2e-5)
