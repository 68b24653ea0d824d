"""Kinematics from specs: actuator drivers from hinge requirements, against brute-force geometry."""

from __future__ import annotations

import math

import numpy as np
import pytest

import emaspec
from emaspec.analyses.kinematics import analyse_kinematics, linkage, ratio_window
from emaspec.analyses.load import phase_moment
from emaspec.checks.loading import load_spec_text
from emaspec.errors import UsageError
from emaspec.physics import kinematics as k
from tests.conftest import SPECS

DEG = math.pi / 180


@pytest.fixture(scope="module")
def aileron():
    spec = emaspec.load_spec(SPECS / "aileron.yaml").spec
    return spec, analyse_kinematics(spec)


def _brute(spec):
    """Length on a fine grid from coordinates, ratio by finite differences: an independent path."""
    t = spec.kinematics.three_bar
    beta = np.linspace(*t.hinge_range, 20001)
    bx = t.arm * np.cos(t.arm_angle + beta)
    by = t.arm * np.sin(t.arm_angle + beta)
    length = np.hypot(bx - t.actuator_pivot[0], by - t.actuator_pivot[1])
    return beta, length, np.gradient(length, beta)


def test_aileron_stroke_force_speed(aileron):
    spec, r = aileron
    _, length, lam = _brute(spec)
    d = {x.name: x for x in r.drivers}
    # grid of 20001 points over 45 deg: the extremes sit at the ends, so only rounding remains
    assert d["actuator_stroke"].value == pytest.approx(length.max() - length.min(), rel=1e-9)
    hinge = spec.limits.hinge
    # F = T / |lam| at its largest; np.gradient is first order at the ends: 1e-4 relative
    assert d["actuator_max_force"].value == pytest.approx(np.max(hinge.max_load / np.abs(lam)), rel=1e-4)
    assert d["actuator_max_force"].governed_by == "limits.hinge.max_load"
    assert d["actuator_max_force"].at_deflection == pytest.approx(-25 * DEG)
    # V = |lam| beta_dot at its largest, inside the range: the ratio's peak, sampled at 1/32 deg
    assert d["actuator_max_speed"].value == pytest.approx(np.max(np.abs(lam)) * hinge.max_speed, rel=1e-5)
    assert -25 * DEG < d["actuator_max_speed"].at_deflection < 20 * DEG
    assert d["actuator_max_acceleration"].governed_by == "limits.hinge.max_acceleration"
    # 2 kW class: 27.4 kN at 62.8 mm/s (paper 4.5.2: about 2 kW at 70 mm/s)
    assert d["actuator_max_force"].value * spec.limits.actuator.max_speed == pytest.approx(1.9e3, rel=0.02)


def test_aileron_mechanism_is_healthy(aileron):
    _, r = aileron
    assert r.unassembled is None and r.dead_point is None
    assert r.min_transmission[0] > 60 * DEG
    assert r.simplified_error[0] < 0.05  # eq 15-16 hold here within 1.5 %


HEAD = (
    "emaspec: 1\nactuator: {id: A, name: n, motion: rotary}\n"
    "limits:\n  hinge: {max_load: 2 kN*m, max_speed: 40 deg/s}\n"
)


def test_fixed_ratio_drivers():
    text = HEAD + "kinematics:\n  fixed_ratio: {ratio: 3, hinge_range: [-20 deg, 20 deg]}\n"
    spec = load_spec_text(text).spec
    d = {x.name: x for x in analyse_kinematics(spec).drivers}
    assert d["actuator_max_force"].value == pytest.approx(2000 / 3) and d["actuator_max_force"].unit == "N*m"
    assert d["actuator_max_speed"].value == pytest.approx(3 * 40 * DEG)
    assert d["actuator_stroke"].value == pytest.approx(3 * 40 * DEG)


def test_four_bar_linkage_inverts_the_rocker():
    text = HEAD + (
        "kinematics:\n  four_bar: {hinge_range: [-20 deg, 20 deg], crank: 50 mm, coupler: 200 mm, rocker: 80 mm,"
        " ground: 200 mm, crank_angle: 90 deg}\n"
    )
    spec = load_spec_text(text).spec
    link = linkage(spec)
    beta = np.linspace(-20, 20, 41) * DEG
    crank = link.output(beta)
    assert crank[20] == pytest.approx(90 * DEG, abs=1e-12)
    turned = np.angle(np.exp(1j * (k.rocker_angle(link.four_bar, crank) - link.rocker_zero)))
    assert turned == pytest.approx(beta, abs=1e-12)
    # the actuator ratio is dtheta2/dbeta, the inverse of Freudenstein's dtheta4/dtheta2
    fd = np.gradient(crank, beta)
    assert link.ratio(beta)[1:-1] == pytest.approx(fd[1:-1], rel=2e-3)
    r = analyse_kinematics(spec)
    assert r.unassembled is None and {x.name for x in r.drivers} >= {"actuator_max_force", "actuator_stroke"}


def test_ratio_window_best_point_is_the_least_feasible_power():
    arms = np.linspace(0.05, 0.12, 8)
    angles = np.radians(np.linspace(60, 120, 13))
    w = ratio_window((-25 * DEG, 20 * DEG), 1900.0, 45 * DEG, 0.35, arms, angles, max_stroke=0.07)
    assert w.best is not None
    i, j = list(arms).index(w.best[0]), list(angles).index(w.best[1])
    assert w.feasible[i, j] and w.peak_power[i, j] == np.min(w.peak_power[w.feasible])
    assert np.all(w.stroke[w.feasible] <= 0.07)
    # power = F_max V_max = T beta_dot * (|lam|max / |lam|min) = T beta_dot * spread
    assert w.peak_power == pytest.approx(1900.0 * 45 * DEG * w.spread, rel=1e-12)


def test_load_model_of_the_spec():
    spec = emaspec.load_spec(SPECS / "aileron.yaml").spec
    # eq 12 by hand, cruise k_beta from its table at 10 kPa: -0.60
    assert phase_moment(spec, "cruise", 10e3, 0.05, 0.3) == pytest.approx(10e3 * (0.02 - 0.1 * 0.05 - 0.60 * 0.3))
    # between table points: linear in q (7.5 kPa -> -0.62)
    assert phase_moment(spec, "cruise", 7.5e3, 0.0, 1.0) == pytest.approx(7.5e3 * (0.02 - 0.62))
    with pytest.raises(UsageError, match=r"phases defined in load\.phases: taxi, take-off, climb, cruise"):
        phase_moment(spec, "cruze", 1.0, 0.0, 0.0)


def test_the_papers_parameters_give_the_same_mechanism():
    # the aileron's 3-bar written with the paper's (R, L_i, beta_i) must give the same
    # stroke and force (the mechanism mirrored: same lengths, same |lam| over the range)
    spec = emaspec.load_spec(SPECS / "aileron.yaml").spec
    bar = linkage(spec).three_bar
    li, bi = float(k.actuator_length(bar, 0.0)), k.initial_angle(bar)
    text = (
        "emaspec: 1\nactuator: {id: A, name: n, motion: linear}\n"
        "limits:\n  hinge: {max_load: 1.9 kN*m}\n"
        f"kinematics:\n  three_bar: {{hinge_range: [-20 deg, 25 deg], arm: 80 mm, initial_length: {li!r} m,"
        f" initial_angle: {-bi!r} rad}}\n"
    )
    paper = analyse_kinematics(load_spec_text(text).spec)
    ours = {d.name: d.value for d in analyse_kinematics(spec).drivers}
    theirs = {d.name: d.value for d in paper.drivers}
    # the paper's beta turns the other way: its [-20, 25] deg is our [-25, 20] deg
    assert theirs["actuator_stroke"] == pytest.approx(ours["actuator_stroke"], rel=1e-9)
    assert theirs["actuator_max_force"] == pytest.approx(ours["actuator_max_force"], rel=1e-9)
