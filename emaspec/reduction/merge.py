"""Merge: the files of a profile into the profile, and every file over the life, each times its ``count``.

A file's partial results are small (sums, bins, fronts, rainflow matrices and residues; its
thermal figures already computed), so a fleet of any size merges in bounded memory as its
files come. Merges run in the mission's own order (profile by profile, each profile's files
sorted by name), whichever worker finished first: the document does not depend on the
order the files were listed in, nor on how the work was split (the floating-point sums
are then the same sums).

The rainflow counts are the counts of the life as one history: each file's flight
``count`` times in a row (Rainflow.repeated), file after file in that order, the residues
joined at each joint (Rainflow.merge) so that the ranges one flight leaves open close with
the next's (the ground-air-ground cycle); a profile's own entry is its files once each, in
order. The residue left at the end counts as half cycles (Rainflow.final, in the document).
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field, replace

import numpy as np

from emaspec import reduced as doc
from emaspec.physics.architecture import front_indices
from emaspec.physics.rainflow import Rainflow
from emaspec.reduced import MAX_SERIES
from emaspec.reduction.accumulate import (
    DamageSums,
    DynamicLoadSums,
    ProfileResult,
    StreamInfo,
    _Extremes,
    _PhaseTotals,
    _Severe,
)


def _phase_merge(a: _PhaseTotals, b: _PhaseTotals) -> _PhaseTotals:
    return _PhaseTotals(
        duration=a.duration + b.duration,
        fatigue=a.fatigue + b.fatigue,
        wear=a.wear + b.wear,
        max_force=max(a.max_force, b.max_force),
        max_speed=max(a.max_speed, b.max_speed),
        max_acceleration=max(a.max_acceleration, b.max_acceleration),
        cube=a.cube + b.cube,
        distance=a.distance + b.distance,
        load_cycles=_then(a.load_cycles, b.load_cycles),
        stroke_cycles=_then(a.stroke_cycles, b.stroke_cycles),
    )


def _then(a, b):
    """Count ``a``, then ``b``: the residues joined in this order (emaspec.physics.rainflow)."""
    return b if a is None else a if b is None else a.merge(b)


def _severe_merge(a: _Severe, b: _Severe) -> _Severe:
    out = _Severe(a.a, a.f, a.v, a.fastest)
    out._merge(b.a, b.f, b.v)
    if b.fastest is not None and (out.fastest is None or abs(b.fastest[2]) > abs(out.fastest[2])):
        out.fastest = b.fastest
    return out


def provenance(r: ProfileResult) -> doc.FileProvenance:
    return doc.FileProvenance(
        file=r.name,
        sha256=r.sha256,
        samples=r.stream.samples,
        step=r.stream.step,
        duration=r.duration,
        count=r.count,
        reading=r.reading,
        segments=list(r.segments[: doc.MAX_SERIES]),
    )


def merged_reading(readings: list[doc.Reading]) -> doc.Reading:
    """The reading of a profile's flights: drops and trims added up, the largest jitter and step (each
    flight's clocks stay with its file)."""
    first = readings[0]
    jitters = [r.jitter for r in readings if r.jitter is not None]
    return doc.Reading(
        duplicates=first.duplicates,
        duplicates_dropped=sum(r.duplicates_dropped for r in readings),
        duplicate_tolerance=first.duplicate_tolerance,
        duplicate_relative=first.duplicate_relative,
        duplicate_differences={
            k: max(r.duplicate_differences.get(k, 0.0) for r in readings)
            for k in sorted({k for r in readings for k in r.duplicate_differences})
        },
        jitter=max(jitters) if jitters else None,
        jitter_tolerance=first.jitter_tolerance,
        largest_step=max(r.largest_step for r in readings),
        max_gap=first.max_gap,
        trimmed=sum(r.trimmed for r in readings),
    )


class ProfileMerge:
    """One profile's files (each once) as one result, merged as they come; its thermal figures are those
    of its worst file. A profile of one file is that file's result, untouched."""

    def __init__(self) -> None:
        self._out: ProfileResult | None = None
        self._first: ProfileResult | None = None
        self._thermals: list = []
        self._files: list[doc.FileProvenance] = []
        self._digest = hashlib.sha256()
        self._count = 0

    def add(self, r: ProfileResult) -> None:
        self._thermals.append(r.thermal)
        self._files.append(provenance(r))
        self._digest.update(f"{r.sha256}  {r.name}\n".encode())
        self._count += r.count
        if self._out is None:
            self._out = self._first = r
            return
        out = self._out
        phases = dict(out.phases)
        for name, p in r.phases.items():
            phases[name] = _phase_merge(phases[name], p) if name in phases else p
        self._out = replace(
            out,
            extremes=out.extremes.merge(r.extremes),
            fatigue=out.fatigue.merge(r.fatigue),
            wear=out.wear.merge(r.wear),
            phases=phases,
            duration=out.duration + r.duration,
            phase_time={k: v.duration for k, v in phases.items()},
            severe=_severe_merge(out.severe, r.severe),
            dynamic_load=out.dynamic_load.merge(r.dynamic_load),
            load_cycles=out.load_cycles.merge(r.load_cycles),
            stroke_cycles=out.stroke_cycles.merge(r.stroke_cycles),
            junction=_then(out.junction, r.junction),
            stream=StreamInfo(
                out.stream.samples + r.stream.samples,
                out.stream.step,
                out.stream.filtered or r.stream.filtered,
                out.stream.change.merge(r.stream.change),
                out.stream.dynamic_filter or r.stream.dynamic_filter,
            ),
        )

    def result(self) -> ProfileResult:
        if len(self._files) == 1:
            return self._first
        from emaspec.reduction.document import worst_thermal

        ref = self._first.ref
        return replace(
            self._out,
            name=ref.file if ref.file is not None else ", ".join(f.file for f in ref.files),
            count=self._count,
            sha256=self._digest.hexdigest(),
            heat=None,
            thermal=worst_thermal(self._thermals),
            files=tuple(self._files),
            segments=(),
            reading=merged_reading([f.reading for f in self._files]),
        )


@dataclass
class Life:
    """The mission over the life, file by file (each times its count): damage accumulators, extremes,
    the equivalent dynamic load, rainflow counts, and the severe points' fronts."""

    fatigue: DamageSums | None = None
    wear: DamageSums | None = None
    extremes: _Extremes | None = None
    dynamic_load: DynamicLoadSums = field(default_factory=lambda: DynamicLoadSums(0.0, 0.0))
    load_cycles: Rainflow | None = None
    stroke_cycles: Rainflow | None = None
    junction: object | None = None  # the junction-temperature count over the life (emaspec.physics.junction)
    count: int = 0
    # severe points (paper eq 19): acceleration, load, speed at the actuator, and the profile of each
    acceleration: np.ndarray = field(default_factory=lambda: np.zeros(0))
    force: np.ndarray = field(default_factory=lambda: np.zeros(0))
    speed: np.ndarray = field(default_factory=lambda: np.zeros(0))
    profile: tuple[str, ...] = ()
    _fastest: tuple | None = None

    def add(self, r: ProfileResult) -> None:
        """One file, ``r.count`` times."""
        fat, wear = r.fatigue.scaled(r.count), r.wear.scaled(r.count)
        self.fatigue = fat if self.fatigue is None else self.fatigue.merge(fat)
        self.wear = wear if self.wear is None else self.wear.merge(wear)
        self.extremes = r.extremes if self.extremes is None else self.extremes.merge(r.extremes)
        self.dynamic_load = self.dynamic_load.merge(r.dynamic_load.scaled(r.count))
        # the file's flight r.count times in a row, after the files before it: residues joined in order
        self.load_cycles = _then(self.load_cycles, r.load_cycles.repeated(r.count))
        self.stroke_cycles = _then(self.stroke_cycles, r.stroke_cycles.repeated(r.count))
        if r.junction is not None:
            self.junction = _then(self.junction, r.junction.repeated(r.count))
        self.count += r.count
        self._severe(r)

    def _severe(self, r: ProfileResult) -> None:
        """The fronts of the fronts so far and of this file's, and the fastest point."""
        a, f, v = r.severe.a, r.severe.f, r.severe.v
        a = np.concatenate((self.acceleration, a))
        f = np.concatenate((self.force, f))
        v = np.concatenate((self.speed, v))
        who = np.array([*self.profile, *[r.ref.id] * r.severe.a.size], dtype=object)
        keep = front_indices(a, f)
        self.acceleration, self.force, self.speed, self.profile = a[keep], f[keep], v[keep], tuple(who[keep])
        if r.severe.fastest is not None and (self._fastest is None or abs(r.severe.fastest[2]) > abs(self._fastest[2])):
            self._fastest = (*r.severe.fastest, r.ref.id)

    def severe_points(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, tuple[str, ...]]:
        """The fronts plus the fastest point, at most MAX_SERIES of them (an even subset beyond)."""
        a, f, v, who = self.acceleration, self.force, self.speed, list(self.profile)
        if self._fastest is not None:
            fa, ff, fv, fid = self._fastest
            a, f, v, who = np.append(a, fa), np.append(f, ff), np.append(v, fv), [*who, fid]
        keep = front_indices(a, f)
        fastest = int(np.argmax(np.abs(v))) if v.size else None
        if fastest is not None:
            keep = np.unique(np.append(keep, fastest))
        if keep.size > MAX_SERIES:  # a front this long is rare; keep an even subset and the fastest
            keep = np.unique(np.append(keep[np.linspace(0, keep.size - 1, MAX_SERIES - 1).astype(int)], fastest))
        return a[keep], f[keep], v[keep], tuple(str(who[i]) for i in keep)
