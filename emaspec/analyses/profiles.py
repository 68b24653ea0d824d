"""Recorded profiles against the spec (``check --deep``): readable, within limits, consistent with the load model.

Each problem is located twice: the finding stands on the spec's ``mission.profiles[i]``
entry, and its message names the data's own place (file, column, row, 1-based data rows).

One streaming pass a profile, chunk by chunk (bounded memory, whatever the record's
length): the limits row by row, and for the load-model comparison mergeable sums per
flight phase (the squares of the recorded moment and of its gap to the model, and the
least-squares normal equations of eq 12 for the fit hint), so the figures do not depend
on the chunk size. The pass also gives each profile's duration and the phase labels it
holds (the flight-duration and missing-phase checks).
"""

from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from emaspec.profile.columns import column_map
from emaspec.spec.model import ProfileRef, Spec


@dataclass(frozen=True)
class ProfileProblem:
    """One problem of profile ``index``: kind is unreadable, limit, load-model, phases, or load-model-agrees
    (not a problem: the figures of a record within the load model's tolerance). ``path`` is the spec
    path that names the file (``mission.profiles[i].file``, or ``.files[j].file`` of a fleet)."""

    index: int
    kind: str
    message: str
    value: float | None = None
    limit: float | None = None
    unit: str | None = None
    names: tuple[str, ...] = ()  # the phase labels of a "phases" problem
    path: tuple = ()
    #: a "limit" problem: where the sample stands (file, column, row), the spec path of the
    #: limit it is beyond, and how many samples of its chunk are, so that a finding can say
    #: the value and the limit in the spec's own units (``message`` says them in SI)
    where: str = ""
    limit_path: tuple = ()
    count: int = 0


@dataclass(frozen=True)
class ProfileSummary:
    """What the pass saw of a readable file of profile ``index``: its duration [s] (last time - first),
    samples, phase labels, and its count over the life."""

    index: int
    duration: float
    samples: int
    phases: tuple[str, ...]
    name: str = ""
    count: int = 1


@dataclass(frozen=True)
class ProfilesCheck:
    problems: tuple[ProfileProblem, ...]
    summaries: tuple[ProfileSummary, ...]

    def of(self, kind: str) -> list[ProfileProblem]:
        return [p for p in self.problems if p.kind == kind]


def _limits(spec: Spec, ref: ProfileRef):
    """(limits section, position unit, load unit) of the record's frame."""
    rotary = ref.at == "hinge" or spec.actuator.motion == "rotary"
    frame = getattr(spec.limits, ref.at) if spec.limits else None
    return frame, ("rad" if rotary else "m"), ("N*m" if rotary else "N")


def check_profiles(
    spec: Spec, folder: Path, chunk_rows: int | None = None, allow_outside: bool = False
) -> ProfilesCheck:
    """Every profile read through once, chunk by chunk: the first problem of each kind, and what it holds.

    The data must come from inside ``folder`` (links and symlinks resolved) unless ``allow_outside``.
    """
    from emaspec.profile.files import mission_files

    problems: list[ProfileProblem] = []
    summaries: list[ProfileSummary] = []
    for f in mission_files(spec, folder):
        _check_file(spec, folder, f, chunk_rows, allow_outside, problems, summaries)
    return ProfilesCheck(tuple(problems), tuple(summaries))


def _check_file(spec: Spec, folder: Path, f, chunk_rows: int, allow_outside: bool, problems, summaries) -> None:
    """One flight (emaspec.profile.files.DataFile: a file, or its segments) of profile f.index, read through once,
    as the reduction reads it (emaspec.profile.record)."""
    from emaspec.profile.readers import ProfileError
    from emaspec.profile.record import record_stream

    i, ref = f.index, spec.mission.profiles[f.index]
    if not all((folder / name).is_file() for name in f.names):
        return  # EMA-SPEC-011 says so already
    found: dict[str, ProfileProblem] = {}
    columns = column_map(ref)
    frame, pos_unit, load_unit = _limits(spec, ref)
    gap = _LoadGap(spec) if _compares_load(spec, ref) else None
    row0, last, first_t, labels = 0, None, None, set()
    try:
        stream = record_stream(spec, ref, folder, f.names, chunk_rows, allow_outside)
        shown = {os.fspath(folder / name): name for name in f.names}
        for cols in stream:
            if frame is not None:
                _limit_problems(i, ref, f.name, cols, frame, pos_unit, load_unit, row0, last, found, stream, shown)
            if gap is not None:
                gap.add(cols, stream.phases)
            if "phase" in cols:  # label codes of the record's Phases
                labels.update(stream.phases.word(int(code)) for code in np.unique(cols["phase"]))
            if first_t is None and cols["time"].size:
                first_t = float(cols["time"][0])
            row0 += cols["time"].size
            last = (float(cols["time"][-1]), float(cols["position"][-1]))
    except ProfileError as exc:
        problems.append(ProfileProblem(i, "unreadable", str(exc), path=f.path))
        return
    problems.extend(dataclasses.replace(p, path=f.path) for p in found.values())
    if last is not None:
        summaries.append(ProfileSummary(i, last[0] - first_t, row0, tuple(sorted(labels)), f.name, f.count))
    missing = sorted(labels - set(_phase_names(spec))) if spec.load and "phase" in columns else []
    if missing:
        text = f"{f.name}: flight phases {', '.join(missing)}"
        problems.append(ProfileProblem(i, "phases", text, float(len(missing)), 0.0, "phases", tuple(missing), f.path))
    result = gap.result(f.name) if gap is not None else None
    if result is not None:
        kind = "load-model" if result[0] > spec.mission.load_tolerance else "load-model-agrees"
        problems.append(ProfileProblem(i, kind, result[1], result[0], spec.mission.load_tolerance, "-", (), f.path))


def _phase_names(spec: Spec) -> list[str]:
    return [p.name for p in spec.load.phases] if spec.load else []


def _compares_load(spec: Spec, ref: ProfileRef) -> bool:
    c = ref.columns
    return bool(spec.load and c and c.q and c.alpha and c.phase and ref.at == "hinge")


def _limit_problems(i, ref, name, cols, frame, pos_unit, load_unit, row0, last, found, stream, shown) -> None:
    """The first sample beyond each limit of the record's frame; ``shown``: stream file -> its name in the spec."""
    checks = []
    if frame.travel:
        low, high = frame.travel
        pos = cols["position"]
        bad = (pos < low) | (pos > high)
        checks.append(("travel", "position", bad, pos, high if np.any(pos > high) else low, pos_unit))
    if frame.max_load is not None:
        load = cols["load"]
        checks.append(("max_load", "load", np.abs(load) > frame.max_load, load, frame.max_load, load_unit))
    if frame.max_speed is not None and cols["time"].size:
        # over the record's step, as the reduction's speeds: the written times' rounding stays out
        x = cols["position"]
        x_prev = np.concatenate(([last[1]], x[:-1])) if last else np.concatenate(([x[0]], x[:-1]))
        speed = (x - x_prev) / stream.step
        checks.append(
            (
                "max_speed",
                "position",
                np.abs(speed) > frame.max_speed * (1 + 1e-9),
                speed,
                frame.max_speed,
                f"{pos_unit}/s",
            )
        )
    for key, role, bad, values, limit, unit in checks:
        limit_path = ("limits", ref.at, key)
        if key == "travel":
            limit_path += (1 if limit == frame.travel[1] else 0,)
        if key in found or not np.any(bad):
            continue
        j = int(np.argmax(bad))
        where, column = stream.locate(row0 + j), column_map(ref)[role]
        if where is not None:  # a file's own row (the stream's files are named from the spec's folder)
            at = f"{shown.get(where[0], where[0])}: column '{column}', row {where[1]}"
        else:  # resampled: a time, not a row
            at = f"{name}: column '{column}', at {cols['time'][j]:.9g} s"
        found[key] = ProfileProblem(
            i,
            "limit",
            f"{at}: {values[j]:.5g} {unit} beyond "
            f"limits.{ref.at}.{key} ({limit:.5g} {unit}); {int(np.count_nonzero(bad))} such samples in this chunk",
            float(values[j]),
            float(limit),
            unit,
            where=at,
            limit_path=limit_path,
            count=int(np.count_nonzero(bad)),
        )


@dataclass
class _PhaseGap:
    """Mergeable sums of one flight phase: samples, sum of T^2, sum of (T - T_model)^2, the fit's normal equations."""

    n: int = 0
    load_sq: float = 0.0
    gap_sq: float = 0.0
    fit: object = None


@dataclass
class _LoadGap:
    """The recorded hinge moment against the load model (eq 12), accumulated chunk by chunk.

    Only the phases the model has count (EMA-MIS-004 names the others). The figures:
    total = sqrt(sum gap^2 / sum T^2) over those phases (RMS gap over RMS moment), and per
    phase sqrt(sum_p gap^2 / n_p) / RMS moment.
    """

    spec: Spec
    phases: dict = field(default_factory=dict)

    def add(self, cols: dict, record) -> None:
        """A chunk whose ``phase`` holds the codes of the ``record``'s labels (its ``word(code)``)."""
        from emaspec.analyses.load import phase_moment, phases
        from emaspec.physics.load import NormalEquations

        known = phases(self.spec)
        labels = cols["phase"]
        for name, code in sorted((record.word(int(code)), code) for code in np.unique(labels)):
            if name not in known:
                continue
            sel = labels == code
            q, alpha, beta, load = cols["q"][sel], cols["alpha"][sel], cols["position"][sel], cols["load"][sel]
            gap = load - phase_moment(self.spec, name, q, alpha, beta)
            p = self.phases.setdefault(name, _PhaseGap(fit=NormalEquations()))
            p.n += int(load.size)
            p.load_sq += float(np.dot(load, load))
            p.gap_sq += float(np.dot(gap, gap))
            p.fit.add(q, alpha, beta, load)

    def result(self, name: str) -> tuple[float, str] | None:
        """(RMS gap over RMS moment [-], a message naming the worst phase and its fit), or None."""
        from emaspec.physics.load import LoadFitError

        n = sum(p.n for p in self.phases.values())
        load_sq = sum(p.load_sq for p in self.phases.values())
        if n == 0 or load_sq == 0.0:
            return None
        ref_rms = math.sqrt(load_sq / n)
        worst, worst_gap = None, -1.0
        for name in sorted(self.phases):
            p = self.phases[name]
            gap = math.sqrt(p.gap_sq / p.n) / ref_rms
            if gap > worst_gap:
                worst, worst_gap = name, gap
        total = math.sqrt(sum(p.gap_sq for p in self.phases.values()) / load_sq)
        try:
            k_c, k_alpha, k_beta = self.phases[worst].fit.solve(worst)
            hint = f"; the record fits k_c={k_c:.4g}, k_alpha={k_alpha:.4g}, k_beta={k_beta:.4g} there"
        except LoadFitError as exc:
            hint = f"; no fit: {exc}"
        return total, (
            f"{name}: the recorded hinge moment differs from load.phases by {100 * total:.1f} % RMS "
            f"(worst phase {worst}: {100 * worst_gap:.1f} %){hint}"
        )
