"""Whatever reduce and render need of a spec, check reports first, located (issue 13, silent wrong answers).

Each spec below passed ``check`` (even ``--deep``) and then made ``reduce`` and ``render``
exit 2 with a message and no line. Now ``check`` gives the located finding, and ``reduce``
prints it and exits 1 as for any spec with errors.
"""

from __future__ import annotations

import numpy as np
import pytest

from emaspec.profile.readers import write_csv

HEAD = "emaspec: 1\nactuator: {id: A-1, name: Aileron, motion: linear}\n"
TRAVEL = "limits:\n  actuator: {travel: [-10 mm, 10 mm]}\n"


@pytest.mark.parametrize(
    "body, code, where",
    [
        ("mission:\n  profiles:\n    - {id: f, file: flight.csv, count: 10, at: actuator}\n", "EMA-SPEC-040", "5:5"),
        (TRAVEL + "mission:\n  profiles:\n    - {id: f, file: flight.csv, count: 10}\n", "EMA-SPEC-041", "7:12"),
        (
            TRAVEL + "mission:\n  profiles:\n    - {id: f, file: flight.csv, count: 10, at: hinge}\n",
            "EMA-SPEC-041",
            "7:48",
        ),
        (
            TRAVEL + "mission:\n  profiles:\n"
            "    - {id: f, file: flight.csv, count: 10, at: actuator, adapt: {load_model: true}}\n",
            "EMA-SPEC-042",
            "7:78",
        ),
    ],
)
def test_check_reports_what_reduce_needs(cli, tmp_path, body, code, where):
    t = np.arange(2000) * 0.01
    write_csv(tmp_path / "flight.csv", {"time": t, "position": 0.001 * np.sin(t), "load": 100 * np.cos(t)})
    spec = tmp_path / "spec.yaml"
    spec.write_text(HEAD + body)
    for deep in ((), ("--deep",)):
        run = cli("check", *deep, str(spec))
        assert run.code == 1 and f"spec.yaml:{where}: [error] {code}" in run.out, run.out
    run = cli("reduce", str(spec), "-o", str(tmp_path / "r.yaml"))
    assert run.code == 1 and code in run.out and not (tmp_path / "r.yaml").exists()
