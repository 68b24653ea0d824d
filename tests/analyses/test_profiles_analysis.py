"""Recorded profiles against the spec: one streaming pass, figures independent of the chunk size.

Reference for the load-model gap: the same figures computed on the whole record at once
with numpy (RMS of recorded minus modelled moment over RMS moment, over the phases the
model has), and the fit hint against emaspec.physics.load.fit_hinge_load on the whole
worst phase. Tolerances: 1e-9 relative, sums in another order (45 000 samples: ~1e-13).
"""

from __future__ import annotations

import re
import shutil

import numpy as np
import pytest

from emaspec.analyses.load import phase_moment
from emaspec.analyses.profiles import check_profiles
from emaspec.checks.loading import load_spec
from emaspec.physics.load import fit_hinge_load
from emaspec.profile.columns import column_map, column_scales
from emaspec.profile.readers import read_profile
from tests.conftest import SPECS


@pytest.fixture(scope="module")
def off_model(tmp_path_factory):
    """The aileron with its cruise k_beta table replaced by a constant 30 % off: a gap above tolerance."""
    folder = tmp_path_factory.mktemp("offmodel")
    shutil.copytree(SPECS / "profiles", folder / "profiles")
    text = (SPECS / "aileron.yaml").read_text(encoding="utf-8")
    text = re.sub(r"k_beta_table: \[\[.*\]\]", "k_beta: -0.42 N*m/Pa/rad", text)
    path = folder / "aileron.yaml"
    path.write_text(text, encoding="utf-8")
    loaded = load_spec(path)
    assert loaded.spec is not None, loaded.findings
    return loaded.spec, folder


def test_chunked_and_whole_give_the_same_figures(off_model):
    spec, folder = off_model
    small = check_profiles(spec, folder, chunk_rows=1000)
    whole = check_profiles(spec, folder, chunk_rows=10_000_000)
    (a,) = small.of("load-model")
    (b,) = whole.of("load-model")
    assert a.value == pytest.approx(b.value, rel=1e-9) and a.message == b.message
    assert small.summaries == whole.summaries


def test_the_gap_is_the_whole_records(off_model):
    spec, folder = off_model
    ref = spec.mission.profiles[0]
    p = read_profile(folder / ref.file, column_map(ref), column_scales(spec, ref))
    known = {x.name for x in spec.load.phases}
    covered = np.isin(p.phase, list(known))
    model = np.zeros_like(p.load)
    for name in known:
        sel = p.phase == name
        model[sel] = phase_moment(spec, name, p.q[sel], p.alpha[sel], p.position[sel])
    expected = np.sqrt(np.mean((p.load - model)[covered] ** 2)) / np.sqrt(np.mean(p.load[covered] ** 2))
    (found,) = check_profiles(spec, folder, chunk_rows=3333).of("load-model")
    assert found.value == pytest.approx(expected, rel=1e-9)
    worst = re.search(r"worst phase (\S+):", found.message).group(1)
    sel = p.phase == worst
    fit = fit_hinge_load(p.q[sel], p.alpha[sel], p.position[sel], p.load[sel], worst).phase(worst)
    assert f"k_beta={fit.k_beta:.4g}" in found.message and f"k_c={fit.k_c:.4g}" in found.message


def test_duration_and_phase_labels(off_model):
    spec, folder = off_model
    (summary,) = check_profiles(spec, folder).summaries
    # the synthetic flight: 44 850 samples at 10 Hz (emaspec.profile.synth), 4484.9 s from first to last
    assert summary.samples == 44850 and summary.duration == pytest.approx(4484.9, abs=1e-9)
    assert {"taxi", "cruise", "landing"} <= set(summary.phases)
