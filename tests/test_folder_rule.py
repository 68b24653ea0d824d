"""The folder rule end to end: check --deep, reduce and render refuse what an HDF5 profile links to outside.

Issue 13 item 1: EMA-SPEC-012 checked the profile's path only, while HDF5 itself follows
external links (and external storage, virtual sources) anywhere. The readers are now told
the spec's folder by every command that reads data; ``--allow-outside`` lifts it.
"""

from __future__ import annotations

import h5py
import numpy as np
import pytest

SPEC = """\
emaspec: 1
actuator: {id: A-1, name: Aileron, motion: linear}
limits:
  actuator: {travel: [-10 mm, 10 mm]}
mission:
  profiles:
    - {id: flight, file: flight.h5, count: 10, at: actuator}
"""


@pytest.fixture
def linked_out(tmp_path):
    """root/spec.yaml whose root/flight.h5 takes its position from ../out/secret.h5 by an external link."""
    root, out = tmp_path / "root", tmp_path / "out"
    root.mkdir()
    out.mkdir()
    t = np.arange(2000) * 0.01
    with h5py.File(out / "secret.h5", "w") as f:
        f["position"] = 0.001 * np.sin(t)
    with h5py.File(root / "flight.h5", "w") as f:
        f["time"], f["load"] = t, 100 * np.cos(t)
        f["position"] = h5py.ExternalLink("../out/secret.h5", "/position")
    (root / "spec.yaml").write_text(SPEC)
    return root / "spec.yaml"


def test_check_deep_reports_the_link_at_the_profile(cli, linked_out):
    run = cli("check", "--deep", str(linked_out))
    assert run.code == 1
    assert ":7:26: [error] EMA-MIS-001" in run.out and "external link to ../out/secret.h5 is outside" in run.out
    assert cli("check", "--deep", "--allow-outside", str(linked_out)).code == 0


def test_reduce_and_render_refuse_it_and_write_nothing(cli, linked_out, tmp_path):
    for args in (("reduce", str(linked_out), "-o", str(tmp_path / "r.yaml")),
                 ("render", str(linked_out), "-o", str(tmp_path / "doc.json"))):  # fmt: skip
        run = cli(*args)
        assert run.code == 2 and "column 'position': an external link to ../out/secret.h5 is outside" in run.err
    assert not (tmp_path / "r.yaml").exists() and not (tmp_path / "doc.json").exists()
    assert cli("reduce", "--allow-outside", str(linked_out), "-o", str(tmp_path / "r.yaml")).code == 0
    assert cli("render", "--allow-outside", str(linked_out), "-o", str(tmp_path / "doc.json")).code == 0


def test_a_profile_symlink_loop_is_located_at_its_line(cli, tmp_path):
    # Path.resolve() raised RuntimeError here (an internal error, exit 2)
    (tmp_path / "loop.csv").symlink_to(tmp_path / "loop.csv")
    (tmp_path / "spec.yaml").write_text(SPEC.replace("flight.h5", "loop.csv"))
    for deep in ((), ("--deep",)):
        run = cli("check", *deep, str(tmp_path / "spec.yaml"))
        assert run.code == 1
        assert ':7:26: [error] EMA-SPEC-011 referenced file "loop.csv" cannot be opened: symlink loop' in run.out
