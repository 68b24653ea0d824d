"""Recorded profiles against the spec (``check --deep``): readable, within limits, consistent with the load model.

Each problem is located twice: the finding stands on the spec's ``mission.profiles[i]``
entry, and its message names the data's own place (file, column, row, 1-based data rows).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from emaspec.profile.columns import column_map, column_scales
from emaspec.spec.model import ProfileRef, Spec


@dataclass(frozen=True)
class ProfileProblem:
    """One problem of profile ``index``: kind is unreadable, limit or load-model."""

    index: int
    kind: str
    message: str
    value: float | None = None
    limit: float | None = None
    unit: str | None = None


def _limits(spec: Spec, ref: ProfileRef):
    """(limits section, position unit, load unit) of the record's frame."""
    rotary = ref.at == "hinge" or spec.actuator.motion == "rotary"
    frame = getattr(spec.limits, ref.at) if spec.limits else None
    return frame, ("rad" if rotary else "m"), ("N*m" if rotary else "N")


def check_profiles(
    spec: Spec, folder: Path, chunk_rows: int = 1_000_000, allow_outside: bool = False
) -> list[ProfileProblem]:
    """Every profile read through, chunk by chunk: the first problem of each kind, per profile.

    The data must come from inside ``folder`` (links and symlinks resolved) unless ``allow_outside``.
    """
    from emaspec.profile.readers import ProfileError, iter_chunks

    problems: list[ProfileProblem] = []
    for i, ref in enumerate(spec.mission.profiles if spec.mission else ()):
        path = folder / ref.file
        if not path.is_file():
            continue  # EMA-SPEC-011 says so already
        columns, scales = column_map(ref), column_scales(spec, ref)
        root = None if allow_outside else folder
        frame, pos_unit, load_unit = _limits(spec, ref)
        found: dict[str, ProfileProblem] = {}
        row0, last = 0, None
        try:
            for cols in iter_chunks(path, columns, scales, chunk_rows, root=root):
                if frame is not None:
                    _limit_problems(i, ref, cols, frame, pos_unit, load_unit, row0, last, found)
                row0 += cols["time"].size
                last = (float(cols["time"][-1]), float(cols["position"][-1]))
        except ProfileError as exc:
            problems.append(ProfileProblem(i, "unreadable", str(exc)))
            continue
        problems.extend(found.values())
        if (
            spec.load
            and ref.columns
            and ref.columns.q
            and ref.columns.alpha
            and ref.columns.phase
            and ref.at == "hinge"
        ):
            gap = _load_model_gap(spec, ref, path, columns, scales, root)
            if gap is not None and gap[0] > spec.mission.load_tolerance:
                problems.append(ProfileProblem(i, "load-model", gap[1], gap[0], spec.mission.load_tolerance, "-"))
    return problems


def _limit_problems(i, ref, cols, frame, pos_unit, load_unit, row0, last, found) -> None:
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
        t = cols["time"]
        x = cols["position"]
        t_prev = np.concatenate(([last[0]], t[:-1])) if last else np.concatenate(([t[0]], t[:-1]))
        x_prev = np.concatenate(([last[1]], x[:-1])) if last else np.concatenate(([x[0]], x[:-1]))
        with np.errstate(invalid="ignore", divide="ignore"):
            speed = np.where(t > t_prev, (x - x_prev) / (t - t_prev), 0.0)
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
        if key in found or not np.any(bad):
            continue
        j = int(np.argmax(bad))
        found[key] = ProfileProblem(
            i,
            "limit",
            f"{ref.file}: column '{column_map(ref)[role]}', row {row0 + j + 1}: {values[j]:.5g} {unit} beyond "
            f"limits.{ref.at}.{key} ({limit:.5g} {unit}); {int(np.count_nonzero(bad))} such rows in this chunk",
            float(values[j]),
            float(limit),
            unit,
        )


def _load_model_gap(spec, ref, path, columns, scales, root) -> tuple[float, str] | None:
    """RMS gap between recorded and modelled hinge moment over RMS moment, and a message naming the worst phase."""
    from emaspec.analyses.load import phase_moment, phases
    from emaspec.physics.load import LoadFitError, fit_hinge_load
    from emaspec.profile.readers import read_profile

    p = read_profile(path, columns, scales, root=root)
    known = phases(spec)
    model = np.zeros_like(p.load)
    covered = np.zeros(p.load.size, dtype=bool)
    for name in np.unique(p.phase):
        if str(name) in known:
            sel = p.phase == name
            model[sel] = phase_moment(spec, str(name), p.q[sel], p.alpha[sel], p.position[sel])
            covered |= sel
    if not covered.any():
        return None
    ref_rms = float(np.sqrt(np.mean(p.load[covered] ** 2)))
    if ref_rms == 0.0:
        return None
    worst, worst_gap = None, -1.0
    for name in np.unique(p.phase[covered]):
        sel = p.phase == name
        gap = float(np.sqrt(np.mean((p.load[sel] - model[sel]) ** 2))) / ref_rms
        if gap > worst_gap:
            worst, worst_gap = str(name), gap
    total = float(np.sqrt(np.mean((p.load[covered] - model[covered]) ** 2))) / ref_rms
    hint = ""
    try:
        fit = fit_hinge_load(p.q[covered], p.alpha[covered], p.position[covered], p.load[covered], p.phase[covered])
        f = fit.phase(worst)
        hint = f"; the record fits k_c={f.k_c:.4g}, k_alpha={f.k_alpha:.4g}, k_beta={f.k_beta:.4g} there"
    except LoadFitError as exc:
        hint = f"; no fit: {exc}"
    return total, (
        f"{ref.file}: the recorded hinge moment differs from load.phases by {100 * total:.1f} % RMS "
        f"(worst phase {worst}: {100 * worst_gap:.1f} %){hint}"
    )
