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
from emaspec.reduction.bench import BENCH_FILES, test_profile_files, write_test_profiles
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


def filter_limits(spec: Spec, dynamics, limits=None):
    """The dynamic filter's limits: ``limits`` where given, else the verified ones (a time-domain
    verification of the spec's dynamics, emaspec.analyses.verification); None without dynamics."""
    if limits is not None or dynamics is None or not dynamics.feasible or dynamics.natural_frequency is None:
        return limits
    if not any(ref.adapt.dynamics for ref in spec.mission.profiles):
        return None
    from emaspec.analyses.verification import filter_limits as choose
    from emaspec.analyses.verification import verify_dynamics

    return choose(spec, dynamics, verify_dynamics(spec, dynamics))


def profile_stream(
    spec: Spec,
    ref: ProfileRef,
    folder: Path,
    dynamics=None,
    chunk_rows: int = 1_000_000,
    limits=None,
    allow_outside: bool = False,
) -> ProfileStream:
    """The profile's actuator-frame chunks, with the spec's mechanism, load model and filter limits handed in."""
    from emaspec.analyses.kinematics import linkage
    from emaspec.analyses.load import load_model

    limits = filter_limits(spec, dynamics, limits)
    return ProfileStream(
        spec, ref, folder, chunk_rows, dynamics, linkage(spec), load_model(spec), limits, allow_outside
    )


def reduce_profile(
    spec: Spec,
    ref: ProfileRef,
    folder: Path,
    dynamics=None,
    chunk_rows: int = 1_000_000,
    progress: Callable[[int], None] | None = None,
    limits=None,
    allow_outside: bool = False,
) -> ProfileResult:
    """One streaming pass over one profile: its partial results (emaspec.reduction.accumulate).

    The data must come from inside ``folder`` unless ``allow_outside`` (emaspec.reduction.read).
    """
    stream = profile_stream(spec, ref, folder, dynamics, chunk_rows, limits, allow_outside)
    fastest = min(tc for _, model in thermal_models(spec) for tc in model.time_constants)
    return accumulate_profile(spec, ref, stream, stroke_range(spec), progress, fastest)


def reduce_spec(
    spec: Spec,
    spec_file: Path,
    dynamics=None,
    chunk_rows: int = 1_000_000,
    progress: Callable[[int], None] | None = None,
    limits=None,
    allow_outside: bool = False,
) -> doc.ReducedDocument:
    """Reduce every profile of the spec's mission: the reduced document (no raw samples).

    ``dynamics``: the DynamicsResult whose model filters the positions; ``limits``: its
    FilterLimits (emaspec.analyses.verification.filter_limits), else found here by the
    time-domain verification. Every profile's data must come from the spec's folder unless
    ``allow_outside``.
    """
    if spec.mission is None:
        raise UsageError("the spec has no mission section: nothing to reduce")
    from emaspec.analyses.architecture import severe_points_van_de_straete

    limits = filter_limits(spec, dynamics, limits)
    results = [
        reduce_profile(spec, ref, spec_file.parent, dynamics, chunk_rows, progress, limits, allow_outside)
        for ref in spec.mission.profiles
    ]
    life = merge_life(results)
    vds = severe_points_van_de_straete(spec, life.acceleration, life.force, life.speed)
    document = reduced_document(spec, spec_file, results, life, vds)
    duty = motor_duty_of(spec, document)
    if duty is None:
        return document
    entry = doc.MotorDuty(
        **{k: v for k, v in vars(duty).items() if k in doc.MotorDuty.model_fields and k != "temperature_limit"},
        temperature_limit=duty.temperature_limit.value if duty.temperature_limit else None,
        temperature_limit_source=duty.temperature_limit.source if duty.temperature_limit else None,
    )
    return document.model_copy(update={"mission": document.mission.model_copy(update={"motor": entry})})


def motor_duty_of(spec: Spec, document: doc.ReducedDocument):
    """The spec motor under the reduced mission (emaspec.analyses.motor.MotorDuty), or None.

    Sized on the largest filtered RMS load of the profiles (the spec's thermal model, else
    the paper's envelope) and the equivalent stall step, filtered by the spec's model.
    """
    from emaspec.analyses.motor import motor_duty

    if not document.profiles:
        return None
    rms = max(p.thermal.rms_filtered for p in document.profiles)
    step = document.mission.equivalent_step
    model = thermal_models(spec)[0][1] if spec.thermal else None
    return motor_duty(
        spec,
        rms,
        "spec model" if spec.thermal else "envelope",
        step.load if step else None,
        step.duration if step else None,
        model,
    )


__all__ = [
    "BENCH_FILES",
    "ProfileResult",
    "damage_laws",
    "filter_limits",
    "motor_duty_of",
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
