"""Figure data for the dynamic model: the curves are the physics functions', the limits the spec's."""

from __future__ import annotations

import math

import numpy as np
import pytest

import emaspec
from emaspec.analyses import dynamics_figures as fig
from emaspec.analyses.dynamics import analyse_dynamics
from emaspec.physics import dynamics as d
from tests.conftest import SPECS


@pytest.fixture(scope="module", params=["tvc.yaml", "aileron.yaml"])
def case(request):
    spec = emaspec.load_spec(SPECS / request.param).spec
    return spec, analyse_dynamics(spec)


def test_operating_area(case):
    spec, r = case
    area = fig.operating_area(spec, r)
    w = 2 * np.pi * area.frequency
    # eq 3 and 4: the saturated bound is 4/pi above the linear one, slope -20 dB/decade
    assert area.voltage_saturated == pytest.approx(4 / math.pi * area.voltage_linear, rel=1e-12)
    assert area.voltage_linear * w == pytest.approx(np.full_like(w, area.voltage_linear[0] * w[0]), rel=1e-12)
    # eq 2: slope -40 dB/decade
    assert area.current_linear * w**2 == pytest.approx(np.full_like(w, area.current_linear[0] * w[0] ** 2), rel=1e-12)
    assert np.all(area.demand == spec.dynamics.harmonic.amplitude)
    assert area.source == ("motor" if spec.motor else "drivers")


def test_bode_is_the_model(case):
    spec, r = case
    b = fig.bode(spec, r)
    i = len(b.frequency) // 2
    w = 2 * math.pi * b.frequency[i]
    assert b.gain[i] == pytest.approx(d.gain(w, r.natural_frequency.value, r.damping.value), rel=1e-12)
    assert len(b.bands) == len(spec.dynamics.harmonic.bands)


def test_step_traces_start_and_settle(case):
    spec, r = case
    limits = (100 * r.max_speed.value, 100 * r.max_acceleration.value)
    for trace in fig.step_traces(spec, r, limits):  # nearly linear: settles within 2 t_r
        assert trace.position[0] == trace.x_from
        assert abs(trace.position[-1] - trace.x_to) <= 0.05 * abs(trace.x_to - trace.x_from)
        assert len(trace.time) <= fig.MAX_POINTS
