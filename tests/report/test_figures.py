"""The document's figures: valid PNGs of the expected size, byte-identical for the same input."""

from __future__ import annotations

import io
import math

import numpy as np
import pytest

pytest.importorskip("matplotlib")

import emaspec
import emaspec.reduction
from emaspec.analyses import dynamics_figures as df
from emaspec.analyses.kinematics import ratio_window
from emaspec.report import figures as F
from tests.conftest import SPECS

WIDE = (round(F.SIZE[0] * F.DPI), round(F.SIZE[1] * F.DPI))  # (width, height) [px]
TALL = (round(F.TALL[0] * F.DPI), round(F.TALL[1] * F.DPI))


@pytest.fixture(scope="module")
def tvc():
    r = emaspec.compute_drivers(SPECS / "tvc.yaml", verify=False)
    return r.check.loaded.spec, r


@pytest.fixture(scope="module")
def aileron():
    r = emaspec.compute_drivers(SPECS / "aileron.yaml", verify=False)
    spec = r.check.loaded.spec
    reduced = emaspec.reduction.reduce_spec(spec, SPECS / "aileron.yaml", r.dynamics)
    return spec, r, reduced


def _size(png: bytes) -> tuple[int, int]:
    """(width, height) of the decoded image; decoding fails loudly on a broken PNG."""
    try:
        from PIL import Image
    except ImportError:
        import matplotlib.image

        h, w = matplotlib.image.imread(io.BytesIO(png), format="png").shape[:2]
        return w, h
    with Image.open(io.BytesIO(png)) as im:
        im.load()
        return im.size


def _check(render, size=WIDE) -> bytes:
    """Render twice: a decodable PNG of ``size``, not trivially small, the same bytes both times."""
    first, second = render(), render()
    assert isinstance(first, bytes)
    assert first.startswith(b"\x89PNG\r\n\x1a\n")
    assert len(first) > 10_000
    assert first == second
    assert _size(first) == size
    assert b"Software" not in first and b"matplotlib" not in first
    return first


@pytest.mark.parametrize("which", ["tvc", "aileron"])
def test_bode(which, request):
    spec, r = request.getfixturevalue(which)[:2]
    b = df.bode(spec, r.dynamics)
    assert b is not None
    _check(lambda: F.bode(b), TALL)


@pytest.mark.parametrize("which", ["tvc", "aileron"])
def test_operating_area(which, request):
    spec, r = request.getfixturevalue(which)[:2]
    area = df.operating_area(spec, r.dynamics)
    unit = "rad" if spec.actuator.motion == "rotary" else "m"
    _check(lambda: F.operating_area(area, unit))


def test_operating_area_without_limits():
    """Drivers without an acceleration give infinite current limits: the figure still draws."""
    f = np.logspace(-1, 1, 50)
    area = df.OperatingArea(
        f, np.full_like(f, 1e-3), np.full_like(f, np.inf), np.full_like(f, np.inf), 0.1 / f, 0.13 / f, "drivers"
    )
    _check(lambda: F.operating_area(area, "m"))


@pytest.mark.parametrize("which", ["tvc", "aileron"])
def test_step_traces(which, request):
    spec, r = request.getfixturevalue(which)[:2]
    traces = df.step_traces(spec, r.dynamics)
    assert traces
    unit = "rad" if spec.actuator.motion == "rotary" else "m"
    _check(lambda: F.step_traces(traces, unit))


@pytest.mark.parametrize("spec_file", ["tvc.yaml", "aileron.yaml"])
def test_pass_region(spec_file):
    from emaspec.analyses.verification import verify_dynamics

    r = emaspec.compute_drivers(SPECS / spec_file, verify=False)
    spec = r.check.loaded.spec
    v = verify_dynamics(spec, r.dynamics)
    m = df.pass_region_map(v, (0.07, 0.08))
    # the chosen pair sits in the mapped window, and every requirement drawn bounds the region
    assert m.speeds[0] <= m.chosen[0] <= m.speeds[-1]
    assert m.accelerations[0] <= m.chosen[1] <= m.accelerations[-1]
    assert m.boundaries and all((~mask & ~m.together).any() for _, mask in m.boundaries)
    _check(lambda: F.pass_region(m, r.dynamics.position_unit), TALL)


def test_step_traces_empty():
    png = F.step_traces([], "m")
    assert png.startswith(b"\x89PNG") and _size(png) == WIDE


def test_ratio_window():
    w = ratio_window(
        (math.radians(-25), math.radians(20)),
        1900.0,
        0.785,
        0.35,
        np.linspace(0.05, 0.12, 15),
        np.radians(np.linspace(60, 120, 25)),
        0.07,
    )
    assert w.best is not None and not w.feasible.all()
    _check(lambda: F.ratio_window(w))


def test_damage_distribution(aileron):
    d = aileron[2].mission.distribution
    _check(lambda: F.damage_distribution(d.edges, d.fatigue, d.wear, aileron[2].position_unit))


def test_thermal(aileron):
    m = aileron[2].mission
    ts = m.thermal_series
    assert ts is not None
    _check(lambda: F.thermal(ts.time, ts.filtered_square_load))
    t = np.linspace(0.0, ts.time[-1], 300)
    step = m.equivalent_step.load**2 * (1.0 - np.exp(-np.minimum(t, m.equivalent_step.duration) / 600.0))
    with_step = _check(lambda: F.thermal(ts.time, ts.filtered_square_load, t, step))
    assert with_step != F.thermal(ts.time, ts.filtered_square_load)


def test_technology(aileron):
    arch = aileron[1].architecture
    assert arch is not None and arch.suitable
    _check(lambda: F.technology(arch))


def test_power_rate(aileron):
    arch = aileron[1].architecture
    assert arch.power_rate is not None
    with_point = _check(lambda: F.power_rate(arch))
    from dataclasses import replace

    without = replace(arch, power_rate=None)
    assert _check(lambda: F.power_rate(without)) != with_point


def test_van_de_straete(aileron):
    spec, r, reduced = aileron
    sp = reduced.mission.severe_points
    per = 2 * math.pi / r.architecture.output_per_rev  # motor radians per output metre at N = 1
    a, f, v = (np.asarray(x, dtype=float) for x in (sp.acceleration, sp.force, sp.speed))
    j = spec.motor.rotor_inertia
    t_star, w_star = spec.motor.peak_torque / math.sqrt(j), math.sqrt(j) * spec.motor.max_speed
    assert a.size <= F.MAX_CURVES  # every severe point of the mission is drawn (its table lists the heaviest)
    _check(lambda: F.van_de_straete(a * per, f / per, v * per, t_star, w_star))
    many = F.MAX_CURVES // a.size + 1  # the cap applies: as many points again, repeated
    _check(lambda: F.van_de_straete(*(np.tile(x, many) for x in (a * per, f / per, v * per)), t_star, w_star))
    # one point, with a range given
    _check(lambda: F.van_de_straete([a[0] * per], [f[0] / per], [v[0] * per], t_star, w_star, n_star=(1e-3, 1.0)))


def test_style_is_not_leaked():
    """Rendering leaves matplotlib's global settings as they were, and ignores the user's."""
    import matplotlib

    f = np.logspace(-1, 1, 50)
    area = df.OperatingArea(f, np.full_like(f, 1e-3), 0.5 / f**2, 0.6 / f**2, 0.1 / f, 0.13 / f, "motor")
    before = dict(matplotlib.rcParams)
    reference = F.operating_area(area, "m")
    assert dict(matplotlib.rcParams) == before
    with matplotlib.rc_context({"lines.linewidth": 7.0, "font.size": 20.0, "axes.grid": False}):
        assert F.operating_area(area, "m") == reference


def test_workers_draw_the_same_bytes(aileron):
    """A figure drawn by emaspec.report.drawing's worker processes is the same PNG as one drawn
    here: the render's output does not depend on ``jobs`` (the drawing fixes style, size, metadata)."""
    from emaspec.report import drawing

    _spec, _r, reduced = aileron
    d = reduced.mission.distribution
    args = (d.edges, d.fatigue, d.wear, reduced.position_unit)
    here = drawing.draw(F.damage_distribution, *args)
    with drawing.workers(2):
        future = drawing.draw(F.damage_distribution, *args)
        assert not isinstance(future, bytes)  # handed to a worker, not drawn here
        there = drawing._result(future)
    assert there == here


def test_load_spectrum(aileron):
    from emaspec.report.document_figures import _spectra

    _spec, _r, reduced = aileron
    load, phases = _spectra(reduced, "load")
    stroke, _ = _spectra(reduced, "stroke")
    assert phases == len(reduced.profiles[0].phases) and load[0][0] == "life"
    # a phase's spectrum over the life is its flight's times the profile's flights
    n = reduced.profiles[0].provenance.count
    assert load[1][2] == [x * n for x in reduced.profiles[0].phases[0].cycles.load.spectrum]
    _check(lambda: F.load_spectrum(load, stroke, reduced.load_unit, reduced.position_unit), TALL)
    # free text drawn literally: a "$" in a phase name is not mathtext (unbalanced, it would raise)
    odd = [(f"cost $5 {label}", *rest) for label, *rest in load]
    _check(lambda: F.load_spectrum(odd, stroke, reduced.load_unit, reduced.position_unit), TALL)
    assert F._plain("_taxi\n$x") == "\u200b_taxi \\$x"  # shown in the legend, literally, on one line


def test_rainflow_matrix(aileron):
    _spec, _r, reduced = aileron
    c = reduced.mission.cycles.load
    _check(lambda: F.rainflow_matrix(c.cells, c.range_edges, c.mean_edges, reduced.load_unit))
    s = reduced.mission.cycles.stroke  # the stroke's matrix too, its axes in the position's unit
    _check(lambda: F.rainflow_matrix(s.cells, s.range_edges, s.mean_edges, reduced.position_unit, "stroke"))


def test_both_rainflow_matrices_are_in_the_document(aileron):
    from emaspec.report.document_figures import cycle_figures

    _spec, _r, reduced = aileron
    names = [f.id for f in cycle_figures(reduced)]
    assert names == ["fig-load-spectrum", "fig-rainflow-matrix", "fig-stroke-rainflow-matrix"]
