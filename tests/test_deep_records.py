"""Issue 19: records that ``check --deep`` and ``reduce`` must judge alike, without an internal
error or a numpy warning: a hinge moment all zero or subnormal, a position that never moves, a
sample step of 10^6 s."""

from __future__ import annotations

import re
import subprocess
import sys

import numpy as np
import pytest

from emaspec.profile.readers import write_csv

# a linear actuator at its own frame with a motor and a nominal torque (EMA-MOT-006 runs), no
# dynamic filter: the record reaches the reduction as it is written
SPEC = """\
emaspec: 1
actuator: {id: A, name: Aileron, motion: linear}
limits:
  actuator: {travel: [-35 mm, 35 mm]}
motor: {peak_torque: 2.5 N*m, nominal_torque: 0.2 N*m, rotor_inertia: 1.5e-5 kg*m^2, max_speed: 12000 rpm}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %}
thermal: {model: one_body, time_constant: 15 min}
mission:
  profiles:
    - id: flight
      file: flight.csv
      count: 1
      at: actuator
      columns: {time: t, position: x, load: f}
      adapt: {dynamics: false}
"""


def _case(folder, t, x, f, spec: str = SPEC):
    write_csv(folder / "flight.csv", {"t": t, "x": x, "f": f})
    (folder / "spec.yaml").write_text(spec, encoding="utf-8")
    return folder / "spec.yaml"


def _run(*args, cwd) -> subprocess.CompletedProcess:
    # the real program with numpy's warnings made errors: one reaching stderr fails the run
    return subprocess.run(
        [sys.executable, "-W", "error", "-m", "emaspec", *args], capture_output=True, text=True, cwd=cwd, timeout=600
    )


T = np.arange(3000) * 0.1
MOVING = 0.01 * np.sin(T)


@pytest.mark.parametrize(
    ("load", "said"),
    [
        (np.zeros(T.size), "(profile flight carries no load)"),
        (np.full(T.size, 5e-324), "(profile flight carries at most 4.941e-324 N, whose damage rounds to zero)"),
        (np.full(T.size, -1e-310), None),  # |F| |V| is a subnormal, not zero: a damage, however small
    ],
    ids=["zero", "subnormal", "tiny"],
)
def test_a_hinge_moment_all_zero_or_subnormal(tmp_path, load, said):
    # was: TypeError at motor_rules.py (EMA-MOT-006 compared a None margin) under check --deep,
    # while reduce and render succeeded; a load that needs no torque has no margin to fall short of
    spec = _case(tmp_path, T, MOVING, load)
    check = _run("check", "--deep", "--no-config", "-f", "json", str(spec), cwd=tmp_path)
    assert check.returncode == 0, check.stderr
    assert check.stderr == "" and "EMA-MOT-006" not in check.stdout
    # no load, no damage: said (a warning), with no word of eq 19, which the moving points still bound
    assert ("EMA-MIS-006" in check.stdout) == (said is not None) and (said is None or said in check.stdout)
    assert "least-torque" not in check.stdout
    reduce = _run("reduce", "--no-config", str(spec), "-o", str(tmp_path / "r.yaml"), cwd=tmp_path)
    assert reduce.returncode == 0 and reduce.stderr == f"wrote {tmp_path / 'r.yaml'}\n"  # and no warning
    assert "torque_margin: null" in (tmp_path / "r.yaml").read_text()


def test_a_position_that_never_moves_warns_nothing_on_stderr(tmp_path):
    # was: "RuntimeWarning: invalid value encountered in multiply" with its source line (eq 19's
    # least-torque search over points with no speed and no acceleration evaluated inf * 0)
    spec = _case(tmp_path, T, np.full(T.size, 0.002), 1000.0 * np.sin(3 * T))
    check = _run("check", "--deep", "--no-config", str(spec), cwd=tmp_path)
    assert check.returncode == 0 and check.stderr == ""
    # what is undefined for it is said, located on the mission's profiles
    assert check.stdout.startswith(
        f"{spec}:10:5: [warning] EMA-MIS-006 the mission's fatigue and wear damage are zero (profile flight never"
        " moves): the reduction gives no equivalent sine nor two-level profile, and no least-torque ratio over the"
        " severe points (eq 19: "
    )
    assert _run("check", "--deep", "--strict", "--no-config", str(spec), cwd=tmp_path).returncode == 1
    out = tmp_path / "r.yaml"
    reduce = _run("reduce", "--no-config", str(spec), "-o", str(out), cwd=tmp_path)
    assert reduce.returncode == 0 and reduce.stderr == f"wrote {out}\n"  # and no warning
    text = out.read_text()
    # undefined for a still record, and said so as nothing: no sine (zero damage), no least-torque ratio
    assert "equivalent_sine: null" in text and "least_torque_ratio: null" in text and "stroke_used: 0.0" in text
    # the severe points hold no speed the differences' rounding made up (1.7e-18 m/s at the record's
    # end once gave a ratio range up to 5.8e17), and eq 19's range is unbounded above
    assert "speed:\n    - 0.0\n    - 0.0\n    - 0.0\n    profile:" in text
    assert "ratio_range:\n    - 0.353678\n    - null\n" in text


def test_the_least_torque_ratio_of_points_that_never_move_is_none():
    from emaspec.analyses.architecture import severe_points_van_de_straete
    from emaspec.spec.load import parse_spec_text

    spec = parse_spec_text(SPEC).spec
    vds = severe_points_van_de_straete(spec, np.zeros(3), np.array([100.0, -50.0, 10.0]), np.zeros(3))
    assert vds.best_ratio is None and vds.best_torque is None
    assert vds.ratio_range[0] > 0 and vds.ratio_range[1] == np.inf


def test_a_sample_step_of_a_million_seconds_fails_check_deep_as_reduce(tmp_path):
    # was: check --deep passed (the reduction's refusal swallowed), reduce exit 2
    t = np.arange(100) * 1e6
    spec = _case(tmp_path, t, 0.01 * np.sin(t / 3e6), 1000.0 * np.sin(t / 1e6))
    check = _run("check", "--deep", "--no-config", str(spec), cwd=tmp_path)
    assert check.returncode == 1 and check.stderr == ""
    line = check.stdout.splitlines()[0]
    assert line.startswith(f"{spec}:11:13: [error] EMA-MIS-005 profile flight flight.csv: ")
    assert (
        "time_interval 1 min cuts its 1.65e+06 min into 1650000 intervals, more than the 1000000"
        " the reduction holds; give at least 1.65 min" in line
    )
    reduce = _run("reduce", "--no-config", str(spec), "-o", str(tmp_path / "r.yaml"), cwd=tmp_path)
    assert reduce.returncode == 2 and "time_interval 60 s cuts its 9.9e+07 s into more than 1000000" in reduce.stderr
    assert not (tmp_path / "r.yaml").exists()
    # a stated interval is where the finding stands; one long enough passes both
    stated = spec.read_text() + "  equivalents: {time_interval: 90 s}\n"
    spec.write_text(stated)
    check = _run("check", "--deep", "--no-config", str(spec), cwd=tmp_path)
    assert check.returncode == 1 and f"{spec}:16:32: [error] EMA-MIS-005" in check.stdout
    spec.write_text(stated.replace("90 s", "100 s"))
    assert _run("check", "--deep", "--no-config", str(spec), cwd=tmp_path).returncode == 0
    assert _run("reduce", "--no-config", str(spec), "-o", str(tmp_path / "r.yaml"), cwd=tmp_path).returncode == 0


def test_a_zero_load_renders_with_a_stated_dynamic_load_rating(tmp_path):
    # was: ZeroDivisionError in the screw's rating requirement (L10 = (C_a / F_RMC)^3) at render and compare
    rated = SPEC.replace("efficiency: 90 %}", "efficiency: 90 %, dynamic_load_rating: 30 kN}")
    spec = _case(tmp_path, T, MOVING, np.zeros(T.size), rated)
    out = tmp_path / "doc.md"
    run = _run("render", "--no-config", str(spec), "-o", str(out), cwd=tmp_path)
    assert run.returncode == 0  # the summary counts the document, its figures and test profiles
    assert re.fullmatch(rf"wrote \d+ files to {re.escape(str(tmp_path))}/: 1 document x 1 format, .+\n", run.stderr)
    assert "of at least 0 N" in out.read_text()
    (tmp_path / "b").mkdir()
    other = _case(tmp_path / "b", T, MOVING, 1000.0 * np.sin(3 * T), rated)
    diff = _run("compare", "--no-config", str(spec), str(other), cwd=tmp_path)
    assert diff.returncode == 0 and diff.stderr == ""


def test_a_loaded_moving_record_has_damage_and_no_such_warning(tmp_path):
    spec = _case(tmp_path, T, MOVING, 1000.0 * np.sin(3 * T))
    check = _run("check", "--deep", "--no-config", str(spec), cwd=tmp_path)
    assert check.returncode == 0 and check.stderr == "" and "EMA-MIS-006" not in check.stdout
