"""The reduction end to end: equivalents proven, chunk-size invariance, no raw samples, exit codes."""

from __future__ import annotations

import gzip
import math
import shutil

import numpy as np
import pytest

import emaspec
from emaspec import reduced as out
from emaspec.reduction import reduce_spec
from tests.conftest import SPECS


@pytest.fixture(scope="module")
def aileron():
    r = emaspec.compute_drivers(SPECS / "aileron.yaml", verify=False)
    return r.check.loaded.spec, r.dynamics


@pytest.fixture(scope="module")
def document(aileron):
    spec, dynamics = aileron
    return reduce_spec(spec, SPECS / "aileron.yaml", dynamics, chunk_rows=7777)


def _close(a, b, rtol):
    if isinstance(a, dict):
        assert a.keys() == b.keys()
        for k in a:
            _close(a[k], b[k], rtol)
    elif isinstance(a, list):
        assert len(a) == len(b)
        for x, y in zip(a, b, strict=True):
            _close(x, y, rtol)
    elif isinstance(a, float) and math.isfinite(a):
        assert b == pytest.approx(a, rel=rtol, abs=1e-300)
    else:
        assert a == b


def test_chunk_size_does_not_change_the_result(aileron, document):
    # issue 5: results do not depend on the chunk size (rtol 1e-12): every state is carried
    spec, dynamics = aileron
    other = reduce_spec(spec, SPECS / "aileron.yaml", dynamics, chunk_rows=1000)
    _close(document.model_dump(), other.model_dump(), 1e-12)


def test_a_thermal_series_kept_on_disk_gives_the_same_document(aileron, document, monkeypatch):
    # issue 12: a long record's thermal block means go to a temporary file past IN_MEMORY values
    # (memory flat in the record's length); the figures read the same values back, so the
    # document is the very same, byte for byte
    from emaspec.reduction import blocks

    spec, dynamics = aileron
    monkeypatch.setattr(blocks, "IN_MEMORY", 1000)
    spills = []
    spill = blocks.BlockSeries._spill
    monkeypatch.setattr(blocks.BlockSeries, "_spill", lambda self: (spills.append(self.size), spill(self)))
    spilled = reduce_spec(spec, SPECS / "aileron.yaml", dynamics, chunk_rows=7777)
    assert spills  # the series did go to the file
    assert out.to_yaml(spilled) == out.to_yaml(document)


def test_equivalent_sine_reproduces_the_damage_and_band(document):
    sine = document.mission.equivalent_sine
    # paper 4.4.2: the same damage within 1 % (the proof integrates one sampled cycle)
    assert sine.proof.ratio == pytest.approx(1.0, abs=0.01)
    centre, half = sine.proof.band_target
    c2, h2 = sine.proof.band_obtained
    bin_width = np.diff(document.mission.distribution.edges)[0]
    # the same band, to a bin of the distribution
    assert c2 == pytest.approx(centre, abs=bin_width) and h2 == pytest.approx(half, abs=bin_width)
    assert sine.frequency == 0.45 and abs(sine.load) == pytest.approx(0.5 * document.mission.extremes.max_force.value)


def test_equivalent_step_reproduces_the_overheat(document):
    step = document.mission.equivalent_step
    # paper 4.6.2: the same worst overheat within 1 % (filtered from cold at 1 s)
    assert step.proof.ratio == pytest.approx(1.0, abs=0.01)
    assert step.duration_source == "cruise" and 0 < step.share_of_max < 1


def test_no_raw_samples_in_the_document(document):
    # every series is capped, and all the numbers together are far fewer than the samples
    samples = document.profiles[0].provenance.samples
    numbers = []

    def walk(x):
        if isinstance(x, dict):
            for v in x.values():
                walk(v)
        elif isinstance(x, list):
            assert len(x) <= out.MAX_SERIES
            for v in x:
                walk(v)
        elif isinstance(x, float):
            numbers.append(x)

    walk(out.as_data(document))
    # a fixed budget, whatever the record's length: the rainflow matrices of load and stroke for
    # the record and each of its 7 phases are the bulk (at most 32 x 32 cells and 98 edges and
    # spectrum points each); this 75 min flight at 10 Hz is a short record, hence samples / 5
    assert len(numbers) < samples / 5


def test_extremes_and_provenance(document):
    p = document.profiles[0]
    assert p.provenance.samples == 44850 and len(p.provenance.sha256) == 64
    assert p.adaptation.dynamics_filtered
    assert {x.phase for x in p.phases} >= {"taxi", "cruise", "landing"}
    assert sum(x.duration for x in p.phases) == pytest.approx(p.provenance.duration, rel=1e-12)
    assert sum(x.fatigue.q_plus for x in p.phases) == pytest.approx(p.fatigue.q_plus, rel=1e-9)
    life = document.mission.fatigue.q_plus
    assert life == pytest.approx(p.fatigue.q_plus * p.provenance.count, rel=1e-12)


def test_reduce_cli_is_deterministic_and_writes_test_profiles(cli, tmp_path):
    a, b = tmp_path / "a.yaml", tmp_path / "b.yaml"
    assert cli("reduce", str(SPECS / "aileron.yaml"), "-o", str(a), "--test-profiles", str(tmp_path / "tp")).code == 0
    assert cli("reduce", str(SPECS / "aileron.yaml"), "-o", str(b)).code == 0
    assert a.read_bytes() == b.read_bytes()
    assert a.read_text().startswith("emaspec_reduced: 1\n")
    assert sorted(p.name for p in (tmp_path / "tp").iterdir()) == [
        "equivalent_sine.csv",
        "equivalent_step.csv",
        "test_profiles.yaml",
    ]


def test_a_failed_reduce_leaves_no_output(cli, tmp_path):
    folder = tmp_path / "spec"
    shutil.copytree(SPECS, folder)
    data = folder / "profiles" / "aileron-flight.csv.gz"
    rows = "".join(f"{i / 10},1,2,3,4,taxi\n" for i in range(50)).replace("1.0,1,", "1.0,x,")
    data.write_bytes(gzip.compress(("t,beta,q,alpha,moment,phase\n" + rows).encode()))
    target = tmp_path / "reduced.yaml"
    run = cli("reduce", str(folder / "aileron.yaml"), "-o", str(target))
    assert run.code == 2 and not target.exists()
    assert "aileron-flight.csv.gz" in run.err and "row" in run.err


def test_reduced_schema_validates_the_document(document):
    import json

    import jsonschema

    jsonschema.validate(out.as_data(document), json.loads(out.reduced_schema_text()))


def test_periodic_thermal_start_matches_the_closed_form():
    # one body, a constant unit square load for T = 4500 s, rest R = 2250 s, tau = 900 s:
    # periodic start y0 = (1 - a) b / (1 - a b), a = exp(-T/tau), b = exp(-R/tau); peak 1 - (1 - y0) a.
    # tolerance: rounding (the held block means are filtered exactly, the rest is one exact block)
    from emaspec.physics import thermal
    from emaspec.reduction.document import _thermal_peak

    model = thermal.one_body(900.0)
    series = (np.ones(4500), 1.0, None)
    a, b = math.exp(-4500 / 900), math.exp(-2250 / 900)
    y0 = (1 - a) * b / (1 - a * b)
    cold = _thermal_peak(model, series, 2250.0)[0]
    periodic = _thermal_peak(model, series, 2250.0, periodic=True)[0]
    assert cold == pytest.approx(1 - a, rel=1e-12)
    assert periodic == pytest.approx(1 - (1 - y0) * a, rel=1e-11) and periodic > cold


HOLD = """emaspec: 1
actuator: {{id: HOLD, name: Thermal hold, motion: linear}}
limits: {{actuator: {{travel: [-10 mm, 10 mm]}}}}
thermal: {thermal}
mission:
  profiles:
    - {{id: hold, file: hold.csv, count: 1, at: actuator, columns: {{time: t, position: x, load: f}}}}
  equivalents: {{step_phase: null}}
"""


@pytest.mark.parametrize(
    "thermal_section",
    [
        "{model: one_body, time_constant: 15 min, start: cold}",
        "{model: two_body, time_constant: 10 min, k_R: 1, k_C: 0.25, start: cold}",
    ],
)
def test_a_constant_load_is_filtered_as_the_circuit_answers(tmp_path, thermal_section):
    # issue 14: a constant 1 000 N held 600 s (10 Hz), through each model: the filtered RMS
    # load is the closed-form step response F sqrt(s(600 s)), s = 1 - sum w_i exp(-t/tau_i)
    # (emaspec.physics.thermal.step_response, tested against the circuit's ODE), and the
    # equivalent stall step of the whole flight is the load itself; tolerance 1e-6 relative
    # (the issue's), the scheme is exact here up to rounding
    from emaspec.physics import thermal
    from emaspec.profile.readers import write_csv
    from emaspec.reduction.document import thermal_models

    t = np.arange(6001) * 0.1
    write_csv(tmp_path / "hold.csv", {"t": t, "x": np.zeros_like(t), "f": np.full_like(t, 1000.0)})
    (tmp_path / "hold.yaml").write_text(HOLD.format(thermal=thermal_section))
    r = emaspec.compute_drivers(tmp_path / "hold.yaml", verify=False)
    assert not [f for f in r.check.findings if f.level == "error"], r.check.findings
    spec = r.check.loaded.spec
    doc = reduce_spec(spec, tmp_path / "hold.yaml", r.dynamics)
    model = thermal_models(spec)[0][1]
    rise = float(thermal.step_response(model, np.array([600.0]))[0])
    figures = doc.profiles[0].thermal
    assert figures.rms_filtered == pytest.approx(1000.0 * math.sqrt(rise), rel=1e-6)
    assert figures.peak_time == pytest.approx(600.0, abs=1e-9)
    step = doc.mission.equivalent_step
    assert step.duration == pytest.approx(600.0) and step.load == pytest.approx(1000.0, rel=1e-6)
    assert step.proof.ratio == pytest.approx(1.0, rel=1e-9)


def test_the_filter_takes_the_documents_limits_and_says_so(aileron, document):
    # issues 10 and 20: the mission filter (paper 4.2.1) is the specified actuator's, the pair the document
    # states (and its FMU carries), never limits the verification shows to miss (the aileron's stated
    # 70 mm/s and 0.08 m/s^2 miss the large step; the document raises the acceleration to 615.3 mm/s^2),
    # carried to the hinge by the ratio at zero deflection (the record's frame)
    from emaspec.analyses.kinematics import linkage
    from emaspec.analyses.verification import document_limits, verify_dynamics

    spec, dynamics = aileron
    speed, accel, _ = document_limits(spec, dynamics, verify_dynamics(spec, dynamics))
    assert (speed, accel) == pytest.approx((0.070, 0.6153), rel=1e-12)  # the shalls' 70 mm/s and 615.3 mm/s^2
    f = document.profiles[0].adaptation.dynamic_filter
    lam0 = abs(float(linkage(spec).ratio(0.0)))
    assert f.source == "normative" and "the stated limits.actuator limits miss dynamics.steps[1]" in f.note
    assert f.speed_limit == pytest.approx(speed / lam0, rel=1e-12)
    assert f.acceleration_limit == pytest.approx(accel / lam0, rel=1e-12)
    assert (f.natural_frequency, f.damping) == (dynamics.natural_frequency.value, dynamics.damping.value)


def test_the_document_says_how_the_profiles_were_adapted(aileron, document):
    # the "filtered through that model" sentence only where a profile was filtered, with its limits
    from emaspec.report.build import _Builder, _filtered

    b = _Builder(aileron[0], None, "aileron.yaml", "aileron")
    said = _filtered(b, document)
    # 70 mm/s (AIL-01-SPEED) over the ratio at zero deflection, 0.0795 m/rad: 0.8807 rad/s = 50.46 deg/s
    assert said.startswith("Recorded profiles were filtered through that model, with the limits 50.46 deg/s and ")
    assert "deg/s" in said and "at the hinge (the document's normative limits" in said
    profile = document.profiles[0]
    raw = profile.model_copy(
        update={
            "adaptation": profile.adaptation.model_copy(update={"dynamics_filtered": False, "dynamic_filter": None})
        }
    )
    unfiltered = document.model_copy(update={"profiles": [raw]})
    assert "filtered through that model" not in _filtered(b, unfiltered) and "not filtered" in _filtered(b, unfiltered)
