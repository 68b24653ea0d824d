"""Accumulate: one streaming pass over a profile's actuator-frame chunks into small partial results.

Each partial result carries its state across chunk boundaries and merges associatively
across profiles (emaspec.reduction.merge):

- extremes (max |F|, |V|, |a| with when and where; stroke used);
- damage integrals Q+ and Q- (paper eq 17, 18) for rolling fatigue and wear with the
  spec's exponents (endurance.fatigue, endurance.wear), per time interval and per stroke
  bin, totals per flight phase;
- the square load's exact mean over blocks of whole sampling intervals, for the thermal
  filters (emaspec.physics.thermal.filter_block_means: a block held at its mean errs by
  at most (h / tau)^2 / 12 of the change of F^2 within it; the block h is chosen from the
  fastest time constant filtered so that this stays under 1e-6, at most 1 s, and the last
  partial block keeps its own length);
- the severe points (paper eq 19): Pareto fronts of (|a|, |F|) and the fastest point;
- with a power module's junction model, the junction temperature's rainflow count and Miner
  damage (emaspec.physics.junction: the losses of the current the load and acceleration need,
  through the module's Foster network; only its reversals are kept).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from emaspec import reduced as doc
from emaspec.errors import UsageError
from emaspec.physics import fatigue, thermal
from emaspec.physics.architecture import front_indices
from emaspec.physics.rainflow import Binning, Rainflow, RangeLaw
from emaspec.profile.readers import ProfileError
from emaspec.reduction.blocks import BlockSeries
from emaspec.reduction.transform import Change, ProfileStream
from emaspec.spec.model import ProfileRef, Spec

THERMAL_BLOCK = 1.0  # [s] longest block of the square-load means (module docstring)
THERMAL_TOLERANCE = 1e-6  # [-] what a block may cost the filtered square load, relative to its change
DEFAULT_FATIGUE = (3.0, 1.0)  # paper 4.4.1: rolling fatigue j = 3, k = 1
DEFAULT_WEAR = (1.0, 1.0)  # wear j = 1, k = 1
# time intervals of the damage integrals one profile may hold (4 sums each, 32 MB at most):
# a 16 h flight at the default 60 s is 960; only a time_interval far below the record's
# sampling step reaches it, and the document bins the distribution to 2000 values anyway
MAX_TIME_INTERVALS = 1_000_000


def damage_laws(spec: Spec) -> tuple[tuple[float, float], tuple[float, float]]:
    """((j, k) of rolling fatigue, (j, k) of wear): the spec's ``endurance`` exponents, else the paper's."""
    e = spec.endurance
    if e is None:
        return DEFAULT_FATIGUE, DEFAULT_WEAR
    return (e.fatigue.j, e.fatigue.k), (e.wear.j, e.wear.k)


def load_laws(spec: Spec) -> tuple[RangeLaw, ...]:
    """The sums of load-range powers the document needs: one a damage-equivalent load asked for
    (mission.equivalents.equivalent_loads, every range), then the S-N curve's two bands (sn_curve)."""
    eq = spec.mission.equivalents
    laws = [RangeLaw(e.exponent) for e in eq.equivalent_loads or ()]
    if eq.sn_curve is not None:
        c = eq.sn_curve
        laws += [RangeLaw(m, lo, hi) for m, lo, hi in fatigue.sn_bands(c.knee_range, c.exponent, c.exponent_below)]
    return tuple(laws)


def new_counts(spec: Spec) -> tuple[Rainflow, Rainflow]:
    """Empty rainflow counts of load and stroke, binned as mission.equivalents.rainflow says."""
    bins = spec.mission.equivalents.rainflow
    load = Rainflow(Binning(bins.load.bins, bins.load.width), load_laws(spec))
    return load, Rainflow(Binning(bins.stroke.bins, bins.stroke.width))


@dataclass
class _Located:
    value: float = -1.0
    time: float = math.nan
    position: float = math.nan
    phase: str | None = None

    def model(self) -> doc.Located:
        return doc.Located(value=max(self.value, 0.0), time=self.time, position=self.position, phase=self.phase)


@dataclass
class _Extremes:
    force: _Located = field(default_factory=_Located)
    speed: _Located = field(default_factory=_Located)
    accel: _Located = field(default_factory=_Located)
    low: float = math.inf
    high: float = -math.inf

    def merge(self, other: _Extremes) -> _Extremes:
        out = _Extremes()
        for name in ("force", "speed", "accel"):
            a, b = getattr(self, name), getattr(other, name)
            setattr(out, name, a if a.value >= b.value else b)
        out.low, out.high = min(self.low, other.low), max(self.high, other.high)
        return out

    def model(self) -> doc.Extremes:
        return doc.Extremes(
            max_force=self.force.model(),
            max_speed=self.speed.model(),
            max_acceleration=self.accel.model(),
            stroke_min=self.low,
            stroke_max=self.high,
            stroke_used=self.high - self.low,
        )


@dataclass
class _PhaseTotals:
    """Per flight phase: duration, damage sums (trapezoid intervals by their start's label), extremes,
    the integrals of |F|^3 |V| and |V| (equivalent dynamic load), the rainflow counts of load and stroke."""

    duration: float = 0.0
    fatigue: np.ndarray = field(default_factory=lambda: np.zeros(2))
    wear: np.ndarray = field(default_factory=lambda: np.zeros(2))
    max_force: float = 0.0
    max_speed: float = 0.0
    max_acceleration: float = 0.0
    cube: float = 0.0  # integral of |F|^3 |V| dt [N^3 m or N^3 m^3 rad]
    distance: float = 0.0  # integral of |V| dt [m or rad]
    load_cycles: Rainflow | None = None
    stroke_cycles: Rainflow | None = None


@dataclass
class _Thermal:
    """Square-load means over blocks of ``per_block`` sampling intervals (filled by the kernel), and the plain sums."""

    step: float
    per_block: int = 1
    blocks: BlockSeries = field(default_factory=BlockSeries)  # block means [N^2], the partial one last
    partial_sum: float = 0.0
    partial_n: int = 0
    sum_sq: float = 0.0
    samples: int = 0

    def finish(self, partial_sum: float, partial_n: int) -> None:
        """The record's end: its last, partial block (``partial_n`` sampling intervals) joins the series."""
        self.partial_sum, self.partial_n = partial_sum, partial_n
        if partial_n:
            self.blocks.append(np.array([partial_sum / partial_n]))

    def series(self) -> tuple[BlockSeries, float, float | None]:
        """The block means [N^2] (read by slices), the block length [s], and the last partial
        block's length [s] or None."""
        last = self.partial_n * self.step if self.partial_n else None
        return self.blocks, self.per_block * self.step, last


@dataclass(eq=False)
class DamageSums:
    """Q+ and Q- of one law (paper eq 17-18), totals, per time interval and per stroke bin: mergeable.

    The arrays carry an under- and an overflow slot (emaspec.physics.fatigue._binned); the time
    intervals grow with the record (edges k * interval from the record's start), so a short
    flight holds a few bins, not a fixed horizon's.
    """

    law: tuple[float, float, float]  # (preload [N], j, k)
    time_edges: np.ndarray
    stroke_edges: np.ndarray
    total: np.ndarray
    by_time: np.ndarray
    by_stroke: np.ndarray

    def merge(self, other: DamageSums) -> DamageSums:
        """Both records' damage; time bins padded to the longer (their edges share the prefix)."""
        if self.law != other.law or not np.array_equal(self.stroke_edges, other.stroke_edges):
            raise ValueError("cannot merge damage sums of different laws or stroke bins")
        a, b = (self, other) if self.time_edges.size >= other.time_edges.size else (other, self)
        by_time = a.by_time.copy()
        by_time[:, : b.by_time.shape[1] - 1] += b.by_time[:, :-1]
        by_time[:, -1] += b.by_time[:, -1]
        by_stroke = self.by_stroke + other.by_stroke
        return DamageSums(self.law, a.time_edges, self.stroke_edges, self.total + other.total, by_time, by_stroke)

    def scaled(self, factor: float) -> DamageSums:
        """Every sum times ``factor``: a record that occurs ``factor`` times."""
        return DamageSums(
            self.law,
            self.time_edges,
            self.stroke_edges,
            self.total * factor,
            self.by_time * factor,
            self.by_stroke * factor,
        )

    def result(self) -> fatigue.DamageResult:
        """The sums as emaspec.physics.fatigue.DamageResult (no peak rates: the reduction uses none)."""
        frozen = lambda a: np.array(a, dtype=float)  # noqa: E731
        preload, j, k = self.law
        return fatigue.DamageResult(
            q_plus=float(self.total[0]),
            q_minus=float(self.total[1]),
            time_edges=self.time_edges,
            q_plus_time=frozen(self.by_time[0, 1:-1]),
            q_minus_time=frozen(self.by_time[1, 1:-1]),
            stroke_edges=self.stroke_edges,
            q_plus_stroke=frozen(self.by_stroke[0, 1:-1]),
            q_minus_stroke=frozen(self.by_stroke[1, 1:-1]),
            peak_plus=None,
            peak_minus=None,
            preload=preload,
            j=j,
            k=k,
            exact=False,
        )


@dataclass(frozen=True)
class DynamicLoadSums:
    """The integrals of |F|^3 |V| dt [N^3 m] and |V| dt [m] (or with N*m, rad): the equivalent dynamic load."""

    cube: float
    distance: float

    def scaled(self, factor: float) -> DynamicLoadSums:
        return DynamicLoadSums(self.cube * factor, self.distance * factor)

    def merge(self, other: DynamicLoadSums) -> DynamicLoadSums:
        return DynamicLoadSums(self.cube + other.cube, self.distance + other.distance)


@dataclass
class _Severe:
    """The mission's severe points so far (paper eq 19): fronts of each chunk merged with the last."""

    a: np.ndarray = field(default_factory=lambda: np.zeros(0))
    f: np.ndarray = field(default_factory=lambda: np.zeros(0))
    v: np.ndarray = field(default_factory=lambda: np.zeros(0))
    fastest: tuple[float, float, float] | None = None  # (a, F, V) at the largest |V|

    def add(self, a: np.ndarray, f: np.ndarray, v: np.ndarray) -> None:
        idx = front_indices(a, f)
        self._merge(a[idx], f[idx], v[idx])
        i = int(np.argmax(np.abs(v)))
        if self.fastest is None or abs(v[i]) > abs(self.fastest[2]):
            self.fastest = (float(a[i]), float(f[i]), float(v[i]))

    def _merge(self, a, f, v) -> None:
        a, f, v = np.concatenate((self.a, a)), np.concatenate((self.f, f)), np.concatenate((self.v, v))
        keep = front_indices(a, f)
        self.a, self.f, self.v = a[keep], f[keep], v[keep]

    def points(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The fronts plus the fastest point."""
        if self.fastest is None:
            return self.a, self.f, self.v
        fa, ff, fv = self.fastest
        return np.append(self.a, fa), np.append(self.f, ff), np.append(self.v, fv)


class _Phases:
    """Flight-phase labels as small integer codes, in order of first appearance (the kernel's phase index)."""

    def __init__(self) -> None:
        self.names: list[str] = []
        self._index: dict[str, int] = {}

    def codes(self, labels: np.ndarray, record) -> np.ndarray:
        """These codes of each sample's label, from the codes of the ``record``'s Phases (its
        ``word(code)`` the label): a look-up table, a new label coded at its first run."""
        labels = np.asarray(labels)
        if labels.size == 0:
            return np.empty(0, dtype=np.int64)
        runs = labels[np.concatenate(([0], np.flatnonzero(labels[1:] != labels[:-1]) + 1))]
        _, first = np.unique(runs, return_index=True)
        table = np.full(len(record.words) + 1, -1, dtype=np.int64)  # the last entry: NO_LABEL (-1)
        for code in runs[np.sort(first)]:  # each label once, in time order: first appearance decides
            name = record.word(int(code))
            index = self._index.get(name)
            if index is None:
                index = self._index[name] = len(self.names)
                self.names.append(name)
            table[code] = index
        return table[labels]


@dataclass
class StreamInfo:
    """What a file's stream saw and did: samples, step [s], whether the position was filtered, the
    filter's model and limits (a reduced-document entry, or None) and how much the adaptation changed."""

    samples: int
    step: float
    filtered: bool
    change: Change
    dynamic_filter: doc.DynamicFilter | None


@dataclass
class ProfileResult:
    """One file's partial results (or a profile's, its files merged), before the document.

    ``name`` the file (from the spec's folder; a flight's segments joined with " + "), ``count``
    its occurrences over the life, ``sha256`` its digest (computed while it was read; of segments,
    the digest of their digests and names in order), ``segments`` the digest of each segment
    (a flight in several files), ``laws`` the (j, k) of fatigue and
    wear; ``thermal`` its thermal figures (emaspec.reduction.document.file_thermal).
    """

    ref: ProfileRef
    name: str
    count: int
    sha256: str
    stream: StreamInfo
    extremes: _Extremes
    fatigue: DamageSums
    wear: DamageSums
    phases: dict[str, _PhaseTotals]
    heat: _Thermal
    duration: float
    phase_time: dict[str, float]
    severe: _Severe
    laws: tuple[tuple[float, float], tuple[float, float]]
    dynamic_load: DynamicLoadSums
    load_cycles: Rainflow
    stroke_cycles: Rainflow
    thermal: object | None = None
    junction: object | None = None  # the junction-temperature count (emaspec.physics.junction.JunctionCount)
    files: tuple = ()  # a merged profile: the provenance of each of its files (doc.FileProvenance)
    segments: tuple = ()  # a flight in several files: its doc.SegmentProvenance, in order
    reading: object | None = None  # how the record was read and what the read measured (doc.Reading)


def accumulate_profile(
    spec: Spec,
    ref: ProfileRef,
    stream: ProfileStream,
    stroke: tuple[float, float],
    progress: Callable[[int], None] | None = None,
    fastest: float = math.inf,
    name: str | None = None,
    count: int | None = None,
    junction=None,
) -> ProfileResult:
    """One streaming pass over a file of a profile: every partial result of the module docstring.

    ``stroke`` [m or rad] is the range the damage is binned over (about zero deflection);
    ``fastest`` [s] the fastest time constant of the thermal models, which sets the block;
    ``name`` and ``count`` the flight's file (or its segments; default: the profile's one flight)
    and its occurrences; ``junction`` the power module's JunctionModel (emaspec.physics.junction) or None.
    The per-sample work is one compiled loop a chunk (emaspec.reduction.kernel); the file's
    digest is computed in a thread beside the read, not in a second pass after it.
    """
    from emaspec.reduction import kernel

    eq = spec.mission.equivalents
    preload = spec.transmission.preload if spec.transmission and spec.transmission.preload else 0.0
    laws = damage_laws(spec)
    (fj, fk), (wj, wk) = laws
    law_array = np.array([preload, fj, fk, wj, wk])
    stroke_edges = np.linspace(stroke[0], stroke[1], eq.stroke_bins + 1)
    n_time = 1
    time_edges = np.arange(n_time + 1) * eq.time_interval
    total = np.zeros(kernel.ROWS)
    by_time = np.zeros((kernel.BINNED, n_time + 2))
    by_stroke = np.zeros((kernel.BINNED, stroke_edges.size + 1))
    carry, extremes = kernel.new_carry(), kernel.new_extremes()
    phases = _Phases()
    phase_time, phase_damage, phase_max = np.zeros(0), np.zeros((kernel.ROWS, 0)), np.zeros((3, 0))
    load_cycles, stroke_cycles = new_counts(spec)
    phase_cycles: list[tuple[Rainflow, Rainflow]] = []
    severe = _Severe()
    junction_count = None
    if junction is not None:
        from emaspec.physics.junction import JunctionCount

        junction_count = JunctionCount(junction)
    heat = None
    heat_state = np.zeros(5)
    no_phase = None
    t_first = t_last = math.nan
    rows = 0
    from emaspec.fileio import sha256_of
    from emaspec.profile.record import flight_names

    given = name or stream.name
    names = flight_names(ref, stream.folder) if given is None else (given,) if isinstance(given, str) else tuple(given)
    stream.name = names
    digests = [_Background(sha256_of, stream.folder / n) for n in names]
    with _Behind() as behind:  # the rainflow counts and severe points of a chunk, on a second thread
        for c in stream:
            if heat is None:
                heat = _Thermal(stream.step)
                heat.per_block = thermal.block_length((fastest,), stream.step, THERMAL_BLOCK, THERMAL_TOLERANCE)
                heat_state[0] = heat.per_block
                t_first = float(c.t[0])
            t_last = float(c.t[-1])
            need = max(1, math.ceil((t_last - t_first) / eq.time_interval))
            if need > MAX_TIME_INTERVALS:
                raise UsageError(
                    f"profile {ref.id}: mission.equivalents.time_interval {eq.time_interval:g} s cuts its"
                    f" {t_last - t_first:g} s into more than {MAX_TIME_INTERVALS} intervals; give a longer one"
                )
            if need > n_time:  # the record goes on: more time intervals (the edges k * interval keep their prefix)
                grown = np.zeros((kernel.BINNED, need + 2))
                grown[:, : n_time + 1] = by_time[:, :-1]
                grown[:, -1] = by_time[:, -1]
                by_time, n_time = grown, need
                time_edges = np.arange(n_time + 1) * eq.time_interval
            if c.phase is None:
                if no_phase is None or no_phase.size < c.t.size:
                    no_phase = np.full(c.t.size, -1, dtype=np.int64)
                codes = no_phase[: c.t.size]
            else:
                codes = phases.codes(c.phase, stream.phases)
            if len(phases.names) > phase_time.size:
                grow = len(phases.names) - phase_time.size
                phase_time = np.concatenate((phase_time, np.zeros(grow)))
                phase_damage = np.concatenate((phase_damage, np.zeros((kernel.ROWS, grow))), axis=1)
                phase_cycles += [new_counts(spec) for _ in range(grow)]
                phase_max = np.concatenate((phase_max, np.zeros((3, grow))), axis=1)
            blocks = np.empty(c.t.size // heat.per_block + 1)
            done = kernel.accumulate(
                *(np.ascontiguousarray(v, dtype=np.float64) for v in (c.t, c.x, c.v, c.a, c.load)),
                codes,
                t_first,
                law_array,
                time_edges,
                stroke_edges,
                carry,
                total,
                by_time,
                by_stroke,
                phase_time,
                phase_damage,
                phase_max,
                extremes,
                heat_state,
                blocks,
            )
            if not (np.isfinite(total).all() and np.isfinite(heat_state[1:4]).all()):
                raise _overflow(ref, c, laws, rows, stream)
            rows += c.t.size
            if done:
                heat.blocks.append(blocks[:done])
            counts = (load_cycles, stroke_cycles, phase_cycles, severe, junction_count, stream.step)
            behind.submit(_count_and_front, c, codes, *counts)
            if progress:
                progress(c.t.size)
        behind.wait()
    if heat is None:
        raise UsageError(f"profile {ref.id}: no samples")
    heat.finish(float(heat_state[1]), int(heat_state[2]))
    heat.sum_sq, heat.samples = float(heat_state[3]), int(heat_state[4])
    for cycles in (load_cycles, stroke_cycles, *(x for pair in phase_cycles for x in pair)):
        cycles.finish()
    if junction_count is not None:
        junction_count.finish()
    fat = DamageSums((preload, fj, fk), time_edges, stroke_edges, total[:2], by_time[:2], by_stroke[:2])
    wear = DamageSums((preload, wj, wk), time_edges, stroke_edges, total[2:], by_time[2:], by_stroke[2:])
    totals = {
        name: _PhaseTotals(
            duration=float(phase_time[i]),
            fatigue=phase_damage[0:2, i].copy(),
            wear=phase_damage[2:4, i].copy(),
            max_force=float(phase_max[0, i]),
            max_speed=float(phase_max[1, i]),
            max_acceleration=float(phase_max[2, i]),
            cube=float(phase_damage[kernel.R_CUBE, i]),
            distance=float(phase_damage[kernel.R_SPEED, i]),
            load_cycles=phase_cycles[i][0],
            stroke_cycles=phase_cycles[i][1],
        )
        for i, name in enumerate(phases.names)
    }
    info = StreamInfo(stream.samples, stream.step, stream.filtered, stream.change, _dynamic_filter(stream))
    stats = stream.record.stats
    rows = list(stats.files.values())
    segments = tuple(
        doc.SegmentProvenance(file=n, sha256=d.result(), rows=k) for n, d, k in zip(names, digests, rows, strict=True)
    )
    return ProfileResult(
        ref,
        " + ".join(names),
        count if count is not None else ref.count,
        segments[0].sha256 if len(segments) == 1 else _digest_of(segments),
        info,
        _extremes_of(extremes, phases.names),
        fat,
        wear,
        totals,
        heat,
        t_last - t_first,
        {p: v.duration for p, v in totals.items()},
        severe,
        laws,
        DynamicLoadSums(float(total[kernel.R_CUBE]), float(total[kernel.R_SPEED])),
        load_cycles,
        stroke_cycles,
        segments=segments if len(segments) > 1 else (),
        reading=_reading(stats),
        junction=junction_count,
    )


def _digest_of(segments) -> str:
    """The digest of a flight in segments: of each one's digest and name, in order (as a fleet's, in its order)."""
    import hashlib

    return hashlib.sha256("".join(f"{s.sha256}  {s.file}\n" for s in segments).encode()).hexdigest()


def _reading(stats) -> doc.Reading:
    """What the read saw (emaspec.profile.readers.RecordStats) as the provenance's entry; each clock listed
    for a multi-rate or resampled record."""
    finite = lambda x: float(x) if math.isfinite(x) else None  # noqa: E731
    clocks = []
    if len(stats.clocks) > 1 or stats.resampled:
        clocks = [
            doc.ClockProvenance(
                time=c.time,
                channels=list(c.roles),
                samples=c.samples,
                step=finite(c.step),
                jitter=c.jitter,
                largest_step=c.largest_step,
                duplicates_dropped=c.dropped,
            )
            for c in stats.clocks
        ]
    return doc.Reading(
        duplicates=stats.duplicates,
        duplicates_dropped=stats.dropped,
        duplicate_tolerance=dict(sorted(stats.tolerance.items())),
        duplicate_relative=stats.relative,
        duplicate_differences={k: v for k, v in stats.differences.items() if v > 0.0},
        jitter=stats.jitter,
        jitter_tolerance=None if stats.resampled else stats.jitter_tolerance,
        largest_step=stats.largest_step,
        max_gap=stats.max_gap,
        trimmed=stats.trimmed,
        clocks=clocks,
    )


def _overflow(ref: ProfileRef, c, laws, rows: int, stream) -> ProfileError:
    """The row where the damage integrals |F|^j |V|^k or the square load leave the float range."""
    (fj, fk), (wj, wk) = laws
    with np.errstate(all="ignore"):
        rates = np.abs(c.load) ** max(fj, wj) * np.abs(c.v) ** max(fk, wk) + c.load * c.load
    bad = ~np.isfinite(rates)
    i = int(np.argmax(bad)) if bad.any() else 0
    name = ref.columns.load if ref.columns else "load"
    message = (
        f"the load {c.load[i]:.6g} at the actuator (speed {c.v[i]:.6g}) puts the damage integrals"
        f" |F|^{fj:g}|V|^{fk:g}, |F|^{wj:g}|V|^{wk:g} or F^2 beyond the float range"
    )
    where = stream.record.locate(rows + i) if stream.record is not None else None
    if where is None:
        return ProfileError(" + ".join(stream.name), f"{message}, at {c.t[i]:.9g} s", name)
    return ProfileError(where[0], message, name, where[1])


class _Background:
    """``work(*args)`` on a thread of its own; ``result()`` waits for it and returns its value (its
    error raised in the caller's thread). The file digest runs so while the stream reads the same
    file (hashlib releases the GIL on large blocks, and the pages are then in the system's cache
    for the reader)."""

    def __init__(self, work, *args) -> None:
        import threading

        self._value, self._error = None, None
        self._thread = threading.Thread(target=self._run, args=(work, args), daemon=True)
        self._thread.start()

    def _run(self, work, args) -> None:
        try:
            self._value = work(*args)
        except BaseException as exc:  # re-raised in the caller's thread by result()
            self._error = exc

    def result(self):
        self._thread.join()
        if self._error is not None:
            raise self._error
        return self._value


def _dynamic_filter(stream) -> doc.DynamicFilter | None:
    """The model and limits the stream's filter used (its limits in the record's frame), or None."""
    if not stream.filtered:
        return None
    finite = lambda x: float(x) if math.isfinite(x) else None  # noqa: E731
    return doc.DynamicFilter(
        natural_frequency=stream.dynamics.natural_frequency.value,
        damping=stream.dynamics.damping.value,
        speed_limit=finite(stream.filter.vm),
        acceleration_limit=finite(stream.filter.am),
        source=stream.limits.source,
        note=stream.limits.note,
    )


class _Behind:
    """A chunk's work that only adds to accumulators of its own (the rainflow counts and the severe
    points), done on a second thread while this one reads, filters and transforms the next chunk
    (the kernels release the GIL). In order, on one thread, so every accumulator sees the same
    calls in the same order as in a serial loop: the same results, byte for byte. At most one
    chunk waits for it (memory: two chunks behind at most)."""

    def __init__(self) -> None:
        import queue
        import threading

        self._queue: queue.Queue = queue.Queue(maxsize=1)
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while (item := self._queue.get()) is not None:
            if self._error is None:
                try:
                    item[0](*item[1])
                except BaseException as exc:  # re-raised in the reading thread by submit() or wait()
                    self._error = exc

    def submit(self, work, *args) -> None:
        """Queue ``work(*args)`` after the work before it (an error of that work raised here)."""
        self._raise()
        self._queue.put((work, args))

    def wait(self) -> None:
        """All the queued work done (its error raised here); the thread ends."""
        self.close()
        self._raise()

    def close(self) -> None:
        if self._thread.is_alive():
            self._queue.put(None)
            self._thread.join()

    def __enter__(self) -> _Behind:
        return self

    def __exit__(self, *exc) -> None:
        self.close()  # also when the stream fails: the thread never outlives the reduction

    def _raise(self) -> None:
        if self._error is not None:
            raise self._error


def _count_and_front(c, codes, load_cycles, stroke_cycles, phase_cycles, severe, junction, step) -> None:
    _count_cycles(c, codes, load_cycles, stroke_cycles, phase_cycles)
    severe.add(c.a, c.load, c.v)
    if junction is not None:
        junction.add(c.load, c.a, step)


def _count_cycles(c, codes, load_cycles, stroke_cycles, phase_cycles) -> None:
    """The chunk into the rainflow counts of the whole record and of each phase (its samples in time order)."""
    load_cycles.add(c.load)
    stroke_cycles.add(c.x)
    if c.phase is None or codes.size == 0:
        return
    starts = np.concatenate(([0], np.flatnonzero(codes[1:] != codes[:-1]) + 1, [codes.size]))
    for lo, hi in itertools.pairwise(starts):
        load, stroke = phase_cycles[int(codes[lo])]
        load.add(c.load[lo:hi])
        stroke.add(c.x[lo:hi])


def _extremes_of(e: np.ndarray, names: list[str]) -> _Extremes:
    """The kernel's extremes array as located extremes (phase codes back to names)."""
    from emaspec.reduction import kernel

    def located(base: int) -> _Located:
        code = int(e[base + 3]) if np.isfinite(e[base + 3]) else -1
        return _Located(float(e[base]), float(e[base + 1]), float(e[base + 2]), names[code] if code >= 0 else None)

    return _Extremes(
        located(kernel.E_F), located(kernel.E_V), located(kernel.E_A), float(e[kernel.E_XMIN]), float(e[kernel.E_XMAX])
    )
