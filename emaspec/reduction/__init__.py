"""The reduction: recorded mission profiles -> equivalent simplified profiles (paper 4.4-4.6).

The pipeline, one module a stage, in the order the data flows:

- ``read``: a profile's columns scaled to SI, chunk by chunk (emaspec.profile.readers);
- ``filter``: the position through the spec's saturated second-order model (paper 4.2.1);
- ``transform``: hinge -> actuator through the kinematics, the load model where asked;
- ``accumulate``: one streaming pass into mergeable partial results (extremes, damage
  integrals of eq 17-18, thermal block means, severe points);
- ``merge``: a profile's files into the profile, and every file times its count over the life;
- ``document``: the reduced document (equivalent sine and stall step with their proofs,
  thermal figures, distributions), and the equivalent test profiles.

This module wires them: it asks the analyses for what the stages are handed (the
mechanism, the load model, the stroke range, the spec motor's feasible ratios). A profile
may name many files (a fleet, emaspec.profile.files): each file is one task, reduced
where it is (serially, or on the workers of a Dask cluster: emaspec.reduction.parallel)
into a small partial result, and the results merge in the mission's order.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from emaspec.errors import UsageError

if TYPE_CHECKING:
    from emaspec import reduced as doc
    from emaspec.reduction.accumulate import ProfileResult
    from emaspec.reduction.transform import ProfileStream
    from emaspec.spec.model import ProfileRef, Spec

# The stages are imported where they are used, not with this package: the accumulation
# loads the compiled kernels (emaspec.native), the document the reduced document's models, the
# readers pyarrow (benchmarks/cold_start.py: what `emaspec reduce` imports before it reads;
# tests/reduction/test_cold_imports.py holds the list).
CHUNK_ROWS = 120_000  # emaspec.profile.readers.base.CHUNK_ROWS (tests/reduction/test_cold_imports.py: equal)

_LAZY = {
    "BENCH_FILES": "emaspec.reduction.bench",
    "test_profile_files": "emaspec.reduction.bench",
    "write_test_profiles": "emaspec.reduction.bench",
    "ProfileResult": "emaspec.reduction.accumulate",
    "damage_laws": "emaspec.reduction.accumulate",
    "rest_time": "emaspec.reduction.document",
    "thermal_models": "emaspec.reduction.document",
    "thermal_start": "emaspec.reduction.document",
}


def __getattr__(name: str):
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'emaspec.reduction' has no attribute {name!r}")


def stroke_range(spec: Spec) -> tuple[float, float]:
    """The range [m or rad] the damage is binned over: limits.actuator.travel, else the kinematics' stroke."""
    limits = spec.limits.actuator if spec.limits else None
    if limits and limits.travel:
        return limits.travel
    import numpy as np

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
    from emaspec.analyses.verification import mission_filter_limits

    return mission_filter_limits(spec, dynamics)


def profile_stream(
    spec: Spec,
    ref: ProfileRef,
    folder: Path,
    dynamics=None,
    chunk_rows: int = CHUNK_ROWS,
    limits=None,
    allow_outside: bool = False,
    name: str | None = None,
) -> ProfileStream:
    """A file's actuator-frame chunks (``name``, default the profile's one file), with the spec's mechanism,
    load model and filter limits handed in."""
    from emaspec.analyses.kinematics import linkage
    from emaspec.analyses.load import load_model
    from emaspec.reduction.transform import ProfileStream

    limits = filter_limits(spec, dynamics, limits)
    return ProfileStream(
        spec, ref, folder, chunk_rows, dynamics, linkage(spec), load_model(spec), limits, allow_outside, name
    )


def reduce_file(
    spec: Spec,
    index: int,
    folder: Path,
    name: str | tuple[str, ...],
    count: int,
    dynamics=None,
    chunk_rows: int = CHUNK_ROWS,
    limits=None,
    allow_outside: bool = False,
    progress: Callable[[int], None] | None = None,
) -> ProfileResult:
    """One flight of profile ``index`` (its file, or its segments in order) in one streaming pass: its
    partial results and thermal figures.

    The task of a worker: everything it needs comes in its arguments, and what it returns is
    small (no sample). ``limits`` are the dynamic filter's (filter_limits, found once).
    """
    from emaspec.analyses.components import junction_model
    from emaspec.reduction.accumulate import accumulate_profile
    from emaspec.reduction.document import file_thermal, thermal_models
    from emaspec.reduction.heap import release_freed_memory

    release_freed_memory()
    ref = spec.mission.profiles[index]
    stream = profile_stream(spec, ref, folder, dynamics, chunk_rows, limits, allow_outside, name)
    fastest = min(tc for _, model in thermal_models(spec) for tc in model.time_constants)
    junction = junction_model(spec)
    r = accumulate_profile(spec, ref, stream, stroke_range(spec), progress, fastest, name, count, junction)
    r.thermal = file_thermal(spec, r)
    return r


def reduce_profile(
    spec: Spec,
    ref: ProfileRef,
    folder: Path,
    dynamics=None,
    chunk_rows: int = CHUNK_ROWS,
    progress: Callable[[int], None] | None = None,
    limits=None,
    allow_outside: bool = False,
) -> ProfileResult:
    """Every file of one profile, each once, merged (emaspec.reduction.merge)."""
    from emaspec.profile.files import profile_files
    from emaspec.reduction.merge import ProfileMerge

    index = spec.mission.profiles.index(ref)
    limits = filter_limits(spec, dynamics, limits)
    merged = ProfileMerge()
    for f in profile_files(ref, index, folder):
        args = (dynamics, chunk_rows, limits, allow_outside, progress)
        merged.add(reduce_file(spec, index, folder, f.names, f.count, *args))
    return merged.result()


def reduce_spec(
    spec: Spec,
    spec_file: str | os.PathLike,
    dynamics=None,
    chunk_rows: int = CHUNK_ROWS,
    progress: Callable[[int], None] | None = None,
    limits=None,
    allow_outside: bool = False,
    workers: int | None = None,
    scheduler: str | None = None,
) -> doc.ReducedDocument:
    """Reduce every file of the spec's mission: the reduced document (no raw samples).

    The defaults are ``emaspec reduce SPEC``'s, and so is the document. ``spec_file``: the spec's
    path (``str`` or ``os.PathLike``). ``dynamics``: the DynamicsResult whose model filters the
    positions; None, the spec's own (analyse_dynamics, the analysis the command hands in from
    emaspec.runner.compute_drivers). ``limits``: its FilterLimits
    (emaspec.analyses.verification.filter_limits); None, found here by the time-domain
    verification (:func:`filter_limits`). Every profile's data must come from the spec's folder unless
    ``allow_outside``. ``workers`` (a local Dask cluster of that many threads) or
    ``scheduler`` (the address of a running one: emaspec.reduction.parallel.check_address) reduce the
    files in parallel, at most one local worker a file and one a core; the document
    is the same, byte for byte, as the serial one. ``progress(samples, files)`` is told of
    what is done.
    """
    if spec.mission is None:
        raise UsageError("the spec has no mission section: nothing to reduce")
    from emaspec.analyses.architecture import severe_points_van_de_straete
    from emaspec.profile.files import mission_files

    if scheduler is not None and workers is None:  # a bad address is refused before the verification runs
        from emaspec.reduction.parallel import check_address

        check_address(scheduler)
    spec_file = Path(spec_file)
    folder = spec_file.parent
    if dynamics is None:  # what the command hands in: compute_drivers(...).dynamics, this same analysis
        from emaspec.analyses.dynamics import analyse_dynamics

        dynamics = analyse_dynamics(spec)
    limits = filter_limits(spec, dynamics, limits)
    files = mission_files(spec, folder)
    if not files:
        raise UsageError("the mission names no data file (a pattern matched none)")
    args = (dynamics, chunk_rows, limits, allow_outside)
    if workers is None and scheduler is None:
        tell = (lambda n: progress(n, 0)) if progress else None

        def serial():
            for f in files:
                r = reduce_file(spec, f.index, folder, f.names, f.count, *args, tell)
                if progress:
                    progress(0, 1)
                yield r

        results = serial()
    else:
        from emaspec.reduction.parallel import reduce_files

        results = reduce_files(spec, folder, files, args, workers, scheduler, progress)
    from emaspec import reduced as doc
    from emaspec.reduction.document import ThermalPick, reduced_document
    from emaspec.reduction.merge import Life, ProfileMerge

    life, pick = Life(), ThermalPick()
    entries: list[ProfileResult] = []
    current, index = None, None
    for f, r in zip(files, results, strict=True):
        life.add(r)
        pick.add(r)
        if f.index != index:
            if current is not None:
                entries.append(current.result())
            current, index = ProfileMerge(), f.index
        current.add(r)
        r.heat = None  # the worst file's blocks stay with the pick (fig 22); the rest go
    entries.append(current.result())
    a, f_, v, _ = life.severe_points()
    vds = severe_points_van_de_straete(spec, a, f_, v)
    document = reduced_document(spec, spec_file, entries, life, pick, vds)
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
    from emaspec.reduction.document import thermal_models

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
    "reduce_file",
    "reduce_profile",
    "reduce_spec",
    "rest_time",
    "stroke_range",
    "test_profile_files",
    "thermal_models",
    "thermal_start",
    "write_test_profiles",
]
