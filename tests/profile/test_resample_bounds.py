"""Issue 19, item 7: a lower bound on ``resample``. The fast check judges what the spec says
(the step against 100 kHz, a typical flight against the grid's sample limit); ``reduce`` and
``check --deep`` judge it against the record's own step before any grid sample is made."""

from __future__ import annotations

import numpy as np
import pytest

from emaspec.profile import synth
from emaspec.profile.readers import ProfileError, Sampling, iter_chunks, write_csv
from emaspec.profile.readers.base import MAX_UPSAMPLING, MIN_RESAMPLE

SPEC = """\
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {travel: [-35 mm, 35 mm]}
mission:
  profiles:
    - id: flight
      file: flight.csv
      count: 1
      at: actuator
      columns: {time: t, position: x, load: f}
      adapt: {dynamics: false}
      resample: {step}
"""
COLUMNS = {"time": "t", "position": "x", "load": "f"}


def _spec(folder, step: str, extra: str = "") -> str:
    """A spec resampling a 300 s record at 10 Hz (the issue's case) onto ``step``."""
    t = np.arange(3000) * 0.1
    write_csv(folder / "flight.csv", {"t": t, "x": 0.01 * np.sin(t), "f": 1e3 * np.sin(3 * t)})
    spec = folder / "spec.yaml"
    spec.write_text(SPEC.replace("{step}", step) + extra, encoding="utf-8")
    return str(spec)


def test_the_absolute_bound_is_the_step_of_synths_highest_rate():
    assert MIN_RESAMPLE == 1.0 / synth.RATE_RANGE[1]


@pytest.mark.parametrize("step", ["1 ns", "1 us", "9.99 us", "5 us"])
def test_the_fast_check_refuses_a_step_under_10_us(cli, tmp_path, step):
    spec = _spec(tmp_path, step)
    run = cli("check", "--no-config", spec)
    assert run.code == 1
    line = run.out.splitlines()[0]
    assert line.startswith(f"{spec}:13:17: [error] EMA-SPEC-043 profile flight: resample {step} is finer than ")
    assert "the step of 100 kHz" in line and "(value " in line and "limit 1e-05, s)" in line


@pytest.mark.parametrize("step", ["10 us", "1 ms", "0.1 s"])
def test_the_fast_check_passes_a_step_from_10_us(cli, tmp_path, step):
    run = cli("check", "--no-config", _spec(tmp_path, step))
    assert run.code == 0 and "EMA-SPEC-043" not in run.out


def test_a_typical_flight_past_the_grid_limit_is_a_warning(cli, tmp_path):
    spec = _spec(tmp_path, "10 us", "endurance: {flight_duration: 2 h}\n")
    run = cli("check", "--no-config", spec)
    assert run.code == 0
    assert (
        f"{spec}:13:17: [warning] EMA-SPEC-043 profile flight: a 2 h flight (endurance.flight_duration "
        f"{spec}:14:30) at resample 10 us is 7.2e+08 samples, past the 500000000 the reduction resamples"
    ) in run.out
    assert cli("check", "--strict", "--no-config", spec).code == 1
    calm = _spec(tmp_path, "1 ms", "endurance: {flight_duration: 2 h}\n")
    assert "EMA-SPEC-043" not in cli("check", "--no-config", calm).out


BOUND = (
    "column 't': resample 0.0005 s is 200 times finer than the record's finest step (0.1 s, the median"
    f" of this column's first steps), past the {MAX_UPSAMPLING} times a grid may be (finer adds no content, only"
    " work); give at least 0.001 s"
)


def test_reduce_and_check_deep_refuse_a_step_finer_than_the_record_allows(cli, tmp_path):
    spec = _spec(tmp_path, "0.5 ms")
    assert cli("check", "--no-config", spec).code == 0  # the fast check cannot see the record's step
    deep = cli("check", "--deep", "--no-config", spec)
    record = tmp_path / "flight.csv"
    assert deep.code == 1 and f"{spec}:8:13: [error] EMA-MIS-001 {record}: {BOUND}\n" in deep.out
    out = tmp_path / "r.yaml"
    run = cli("reduce", "--no-config", spec, "-o", str(out))
    assert run.code == 2 and run.err == f"emaspec: {record}: {BOUND}\n" and not out.exists()
    # at the bound the record reduces
    ok = _spec(tmp_path, "1 ms")
    assert cli("reduce", "--no-config", ok, "-o", str(out)).code == 0 and out.exists()


def test_the_record_bound_comes_before_any_grid_sample(tmp_path):
    _spec(tmp_path, "1 ms")
    stream = iter_chunks(tmp_path / "flight.csv", COLUMNS, sampling=Sampling(resample=1e-5), chunk_rows=1000)
    with pytest.raises(ProfileError, match=r"give at least 0\.001 s"):
        next(stream)
    assert stream.stats.samples == 0


@pytest.mark.parametrize("step", [1e-9, 1e-6, 5e-324])
def test_a_library_caller_is_refused_on_the_call(tmp_path, step):
    # the reader's own bound, for a caller that never ran the spec's checks: before any file is read
    _spec(tmp_path, "1 ms")
    with pytest.raises(ProfileError, match=r"resample .* s is finer than 1e-05 s, the step of 100 kHz"):
        iter_chunks(tmp_path / "flight.csv", COLUMNS, sampling=Sampling(resample=step))
