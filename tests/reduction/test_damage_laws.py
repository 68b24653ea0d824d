"""The damage exponents of the spec (``endurance.fatigue``, ``endurance.wear``) reach the reduction.

Reference: paper eq 18 (no preload, F_tr = 0): Q+ = integral of |F|^j [F >= 0] |V|^k dt.
On a record at the actuator with a constant load F > 0 and a constant speed V (a position
ramp, no dynamic filter: speeds are second-order differences, exact on a ramp, its ends
included), the trapezoid over samples t_i = i dt, i = 0 .. n-1, gives exactly
Q+ = F^j V^k T, T = (n - 1) dt, and Q- = 0.
Changing j from 3 to 3.333 (roller screws) multiplies Q+ by F^0.333 exactly; changing k
multiplies it by V^(k' - k). Tolerances: 1e-12 relative, the rounding of a few thousand sums.
"""

from __future__ import annotations

import numpy as np
import pytest

from emaspec.checks.loading import load_spec
from emaspec.reduction import reduce_spec

F, V, DT, N = 2500.0, 0.01, 0.01, 3001  # [N], [m/s], [s], samples: T = 30 s

SPEC = """\
emaspec: 1
actuator: {{id: A, name: Ramp, motion: linear}}
limits:
  actuator: {{travel: [-50 mm, 50 mm]}}
endurance:
  fatigue: {{j: {fj}, k: {fk}}}
  wear: {{j: {wj}, k: {wk}}}
mission:
  profiles:
    - id: ramp
      file: ramp.csv
      count: 10
      at: actuator
      columns: {{time: t, position: x, load: f}}
      units: {{time: s, position: m, load: N}}
      adapt: {{dynamics: false}}
"""


def _reduce(tmp_path, fj=3, fk=1, wj=1, wk=1):
    folder = tmp_path / f"{fj}-{fk}-{wj}-{wk}"
    folder.mkdir()
    t = np.arange(N) * DT
    rows = "".join(f"{ti:.2f},{V * ti - 0.015:.17g},{F:g}\n" for ti in t)
    (folder / "ramp.csv").write_text("t,x,f\n" + rows, encoding="utf-8")
    path = folder / "spec.yaml"
    path.write_text(SPEC.format(fj=fj, fk=fk, wj=wj, wk=wk), encoding="utf-8")
    loaded = load_spec(path)
    assert loaded.spec is not None, loaded.findings
    return reduce_spec(loaded.spec, path)


def test_fatigue_exponent_j_changes_q_by_the_closed_form(tmp_path):
    base = _reduce(tmp_path)
    roller = _reduce(tmp_path, fj=3.333)
    duration = (N - 1) * DT
    q3 = base.profiles[0].fatigue.q_plus
    assert q3 == pytest.approx(F**3 * V * duration, rel=1e-12)
    assert roller.profiles[0].fatigue.q_plus / q3 == pytest.approx(F**0.333, rel=1e-12)
    assert roller.profiles[0].fatigue.j == 3.333 and roller.mission.fatigue.j == 3.333
    # over the life: times the count (10), for both laws alike
    assert roller.mission.fatigue.q_plus == pytest.approx(10 * roller.profiles[0].fatigue.q_plus, rel=1e-12)
    assert roller.profiles[0].fatigue.q_minus == 0.0
    # the wear integral is the wear law's, untouched by the fatigue exponent
    assert roller.profiles[0].wear.q_plus == pytest.approx(base.profiles[0].wear.q_plus, rel=1e-12)


def test_speed_exponent_k_and_the_wear_law(tmp_path):
    base = _reduce(tmp_path)
    changed = _reduce(tmp_path, fk=1.5, wj=2, wk=0.5)
    duration = (N - 1) * DT
    assert changed.profiles[0].fatigue.q_plus / base.profiles[0].fatigue.q_plus == pytest.approx(V**0.5, rel=1e-12)
    assert changed.profiles[0].wear.q_plus == pytest.approx(F**2 * V**0.5 * duration, rel=1e-12)
    assert (changed.profiles[0].wear.j, changed.profiles[0].wear.k) == (2.0, 0.5)
    # per flight phase and in the equivalent sine, the same laws (the sine's proof runs them)
    sine = changed.mission.equivalent_sine
    assert sine.proof.ratio == pytest.approx(1.0, abs=0.01)
