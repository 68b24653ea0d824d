"""The rest between flights counts (paper 4.6.2): a stated rest makes flights start from their periodic state.

Reference, closed form: a one-body filter (eq 21, tau) fed a constant square load F^2 for
T, then nothing for a rest R, repeated: the periodic start y0 solves y0 = (1 - (1 - y0) a) b,
a = exp(-T/tau), b = exp(-R/tau), so y0 = (1 - a) b / (1 - a b) and the peak, at the end of
the flight, is F^2 (1 - (1 - y0) a); from cold it is F^2 (1 - a), whatever the rest; with
no rest the periodic state is the steady one, F^2. The reduced document's filtered RMS
load (spec model) is the square root of that peak. Tolerance 1e-4 relative: the record's
ends are 1 s blocks (the FOH ramp of the first block: ~1 s / 900 s of e^-5).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from emaspec.checks.loading import load_spec
from emaspec.reduction import reduce_spec

F, T, TAU = 1000.0, 4500.0, 900.0

SPEC = """\
emaspec: 1
actuator: {{id: A, name: Hold, motion: linear}}
limits:
  actuator: {{travel: [-50 mm, 50 mm]}}
thermal: {{model: one_body, time_constant: 900 s{rest}}}
mission:
  profiles:
    - {{id: hold, file: hold.csv, count: 1, at: actuator, adapt: {{dynamics: false}}}}
  equivalents: {{step_phase: null}}
"""


def _thermal(tmp_path, rest: str):
    folder = tmp_path / f"case{len(list(tmp_path.iterdir()))}"
    folder.mkdir()
    t = np.arange(0.0, T + 1.0, 1.0)
    (folder / "hold.csv").write_text("time,position,load\n" + "".join(f"{x:g},0,{F:g}\n" for x in t), encoding="utf-8")
    path = folder / "spec.yaml"
    path.write_text(SPEC.format(rest=rest), encoding="utf-8")
    loaded = load_spec(path)
    assert loaded.spec is not None, loaded.findings
    return reduce_spec(loaded.spec, path).profiles[0].thermal


def test_a_stated_rest_counts_through_the_periodic_start(tmp_path):
    a, b = math.exp(-T / TAU), math.exp(-0.5 * T / TAU)
    y0 = (1 - a) * b / (1 - a * b)
    no_rest = _thermal(tmp_path, ", rest_share: 0 %")
    half = _thermal(tmp_path, ", rest_share: 50 %")
    stated = _thermal(tmp_path, ", rest_time: 2250 s")
    cold = _thermal(tmp_path, ", rest_share: 50 %, start: cold")
    unstated = _thermal(tmp_path, "")
    assert [x.start for x in (no_rest, half, stated, cold, unstated)] == ["periodic"] * 3 + ["cold"] * 2
    assert no_rest.rms_filtered == pytest.approx(F, rel=1e-4)
    assert half.rms_filtered == pytest.approx(F * math.sqrt(1 - (1 - y0) * a), rel=1e-4)
    assert stated.rms_filtered == pytest.approx(half.rms_filtered, rel=1e-12)
    # from cold, the rest changes nothing (EMA-THM-001 says so when a rest is stated)
    assert cold.rms_filtered == pytest.approx(F * math.sqrt(1 - a), rel=1e-4)
    assert unstated.rms_filtered == pytest.approx(cold.rms_filtered, rel=1e-12)
    assert half.rms_filtered > cold.rms_filtered


def test_the_periodic_state_in_closed_form_is_the_repeated_flights():
    # reference: flights with their rest repeated from cold until the state settles (the
    # definition of the periodic state); the closed form's fixed point must give the same
    # peak and time, on a random load and for one and two bodies (1e-12: rounding only)
    from emaspec.physics import thermal
    from emaspec.reduction.document import _thermal_peak

    means = np.random.default_rng(3).uniform(0.0, 1e7, 4485)
    for model in (thermal.one_body(900.0), thermal.two_body(1200.0, 0.25, 0.25), thermal.two_body(600.0, 1, 0.5)):
        start = thermal.initial_state(model)
        for _ in range(200):
            _, state = thermal.filter_block_means(model, means, 1.0, start, 0.9)
            _, state = thermal.filter_block_means(model, np.zeros(1), 2242.0, state)
            settled = max(abs(a - b) for a, b in zip(state.x, start.x, strict=True)) <= 1e-15 * state.peak
            start = thermal.FilterState(x=state.x)
            if settled:
                break
        _, repeated = thermal.filter_block_means(model, means, 1.0, start, 0.9)
        peak, when = _thermal_peak(model, (means, 1.0, 0.9), 2242.0, periodic=True)
        assert peak == pytest.approx(repeated.peak, rel=1e-12) and when == repeated.peak_time
