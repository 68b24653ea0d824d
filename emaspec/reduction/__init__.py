"""The reduction: recorded mission profiles -> equivalent simplified profiles (paper 4.4-4.6).

The pipeline, one module a stage, in the order the data flows:

- ``read``: a profile's columns scaled to SI, chunk by chunk (emaspec.profile.readers);
- ``filter``: the position through the spec's saturated second-order model (paper 4.2.1);
- ``transform``: hinge -> actuator through the kinematics, the load model where asked;
- ``accumulate``: one streaming pass into mergeable partial results (extremes, damage
  integrals of eq 17-18, thermal block means, severe points);
- ``merge``: every profile times its count, over the life;
- ``document``: the reduced document (equivalent sine and stall step with their proofs,
  thermal figures, distributions), and the equivalent test profiles.

This module wires them: it asks the analyses for what the stages are handed (the
mechanism, the load model, the stroke range, the spec motor's feasible ratios).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from emaspec.errors import UsageError
from emaspec.output import reduced as doc
from emaspec.reduction.accumulate import ProfileResult, accumulate_profile, damage_laws
from emaspec.reduction.bench import test_profile_files, write_test_profiles
from emaspec.reduction.document import (
    reduced_document,
    rest_time,
    thermal_models,
    thermal_start,
)
from emaspec.reduction.merge import merge_life
from emaspec.reduction.transform import ProfileStream
from emaspec.spec.model import ProfileRef, Spec


def stroke_range(spec: Spec) -> tuple[float, float]:
    """The range [m or rad] the damage is binned over: limits.actuator.travel, else the kinematics' stroke."""
    limits = spec.limits.actuator if spec.limits else None
    if limits and limits.travel:
        return limits.travel
    from emaspec.analyses.kinematics import analyse_kinematics

    k = analyse_kinematics(spec)
    if k is not None and k.output.size:
        zero = float(np.interp(0.0, k.beta, k.output))
        return float(k.output.min()) - zero, float(k.output.max()) - zero
    raise UsageError("reduce needs limits.actuator.travel (or kinematics) to bin the damage over the stroke")


def profile_stream(spec: Spec, ref: ProfileRef, folder: Path, dynamics=None, chunk_rows: int = 1_000_000):
    """The profile's actuator-frame chunks, with the spec's mechanism and load model handed in."""
    from emaspec.analyses.kinematics import linkage
    from emaspec.analyses.load import load_model

    return ProfileStream(spec, ref, folder, chunk_rows, dynamics, linkage(spec), load_model(spec))


def reduce_profile(
    spec: Spec,
    ref: ProfileRef,
    folder: Path,
    dynamics=None,
    chunk_rows: int = 1_000_000,
    progress: Callable[[int], None] | None = None,
) -> ProfileResult:
    """One streaming pass over one profile: its partial results (emaspec.reduction.accumulate)."""
    stream = profile_stream(spec, ref, folder, dynamics, chunk_rows)
    return accumulate_profile(spec, ref, stream, stroke_range(spec), progress)


def reduce_spec(
    spec: Spec,
    spec_file: Path,
    dynamics=None,
    chunk_rows: int = 1_000_000,
    progress: Callable[[int], None] | None = None,
) -> doc.ReducedDocument:
    """Reduce every profile of the spec's mission: the reduced document (no raw samples)."""
    if spec.mission is None:
        raise UsageError("the spec has no mission section: nothing to reduce")
    from emaspec.analyses.architecture import severe_points_van_de_straete

    results = [
        reduce_profile(spec, ref, spec_file.parent, dynamics, chunk_rows, progress) for ref in spec.mission.profiles
    ]
    life = merge_life(results)
    vds = severe_points_van_de_straete(spec, life.acceleration, life.force, life.speed)
    return reduced_document(spec, spec_file, results, life, vds)


__all__ = [
    "ProfileResult",
    "damage_laws",
    "profile_stream",
    "reduce_profile",
    "reduce_spec",
    "rest_time",
    "stroke_range",
    "test_profile_files",
    "thermal_models",
    "thermal_start",
    "write_test_profiles",
]
