"""Accumulate: one streaming pass over a profile's actuator-frame chunks into small partial results.

Each partial result carries its state across chunk boundaries and merges associatively
across profiles (emaspec.reduction.merge):

- extremes (max |F|, |V|, |a| with when and where; stroke used);
- damage integrals Q+ and Q- (paper eq 17, 18) for rolling fatigue and wear with the
  spec's exponents (endurance.fatigue, endurance.wear), per time interval and per stroke
  bin, totals per flight phase;
- the square load averaged over one-second blocks, for the thermal analysis (the
  filters' time constants are minutes: a 1 s block mean changes the filtered value by
  about (1 s / tau)^2 / 12 < 1e-6 relative, and keeps the thermal passes cheap);
- the severe points (paper eq 19): Pareto fronts of (|a|, |F|) and the fastest point.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from emaspec.errors import UsageError
from emaspec.output import reduced as doc
from emaspec.physics import fatigue
from emaspec.physics.architecture import front_indices
from emaspec.reduction.transform import ProfileStream
from emaspec.spec.model import ProfileRef, Spec

THERMAL_BLOCK = 1.0  # [s] block of the square-load means (module docstring)
DEFAULT_FATIGUE = (3.0, 1.0)  # paper 4.4.1: rolling fatigue j = 3, k = 1
DEFAULT_WEAR = (1.0, 1.0)  # wear j = 1, k = 1


def damage_laws(spec: Spec) -> tuple[tuple[float, float], tuple[float, float]]:
    """((j, k) of rolling fatigue, (j, k) of wear): the spec's ``endurance`` exponents, else the paper's."""
    e = spec.endurance
    if e is None:
        return DEFAULT_FATIGUE, DEFAULT_WEAR
    return (e.fatigue.j, e.fatigue.k), (e.wear.j, e.wear.k)


@dataclass
class _Located:
    value: float = -1.0
    time: float = math.nan
    position: float = math.nan
    phase: str | None = None

    def add(self, values, t, x, phase) -> None:
        a = np.abs(values)
        i = int(np.argmax(a))
        if a[i] > self.value:
            self.value, self.time, self.position = float(a[i]), float(t[i]), float(x[i])
            self.phase = None if phase is None else str(phase[i])

    def model(self) -> doc.Located:
        return doc.Located(value=max(self.value, 0.0), time=self.time, position=self.position, phase=self.phase)


@dataclass
class _Extremes:
    force: _Located = field(default_factory=_Located)
    speed: _Located = field(default_factory=_Located)
    accel: _Located = field(default_factory=_Located)
    low: float = math.inf
    high: float = -math.inf

    def add(self, c) -> None:
        self.force.add(c.load, c.t, c.x, c.phase)
        self.speed.add(c.v, c.t, c.x, c.phase)
        self.accel.add(c.a, c.t, c.x, c.phase)
        self.low, self.high = min(self.low, float(c.x.min())), max(self.high, float(c.x.max()))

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
    """Per flight phase: duration, damage sums (trapezoid intervals by their start's label), extremes."""

    duration: float = 0.0
    fatigue: np.ndarray = field(default_factory=lambda: np.zeros(2))
    wear: np.ndarray = field(default_factory=lambda: np.zeros(2))
    max_force: float = 0.0
    max_speed: float = 0.0
    max_acceleration: float = 0.0


@dataclass
class _Thermal:
    """Square-load means over THERMAL_BLOCK blocks, carried across chunks."""

    step: float
    per_block: int = 0
    blocks: list = field(default_factory=list)
    partial_sum: float = 0.0
    partial_n: int = 0
    sum_sq: float = 0.0
    samples: int = 0

    def add(self, load: np.ndarray) -> None:
        if self.per_block == 0:
            self.per_block = max(1, round(THERMAL_BLOCK / self.step))
        sq = load * load
        self.sum_sq += float(sq.sum())
        self.samples += sq.size
        i = 0
        if self.partial_n:
            take = min(self.per_block - self.partial_n, sq.size)
            self.partial_sum += float(sq[:take].sum())
            self.partial_n += take
            i = take
            if self.partial_n == self.per_block:
                self.blocks.append(self.partial_sum / self.per_block)
                self.partial_sum, self.partial_n = 0.0, 0
        rest = sq[i:]
        whole = rest.size // self.per_block
        if whole:
            self.blocks.extend(rest[: whole * self.per_block].reshape(whole, self.per_block).mean(axis=1).tolist())
        tail = rest[whole * self.per_block :]
        if tail.size:
            self.partial_sum, self.partial_n = float(tail.sum()), tail.size

    def series(self) -> tuple[np.ndarray, float]:
        """The block means [N^2] and the block length [s] (the last partial block included)."""
        blocks = list(self.blocks)
        if self.partial_n:
            blocks.append(self.partial_sum / self.partial_n)
        return np.asarray(blocks), self.per_block * self.step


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


@dataclass
class ProfileResult:
    """One profile's partial results, before the document; ``laws`` the (j, k) of fatigue and wear."""

    ref: ProfileRef
    stream: ProfileStream
    extremes: _Extremes
    fatigue: fatigue.DamageAccumulator
    wear: fatigue.DamageAccumulator
    phases: dict[str, _PhaseTotals]
    heat: _Thermal
    duration: float
    phase_time: dict[str, float]
    severe: _Severe
    laws: tuple[tuple[float, float], tuple[float, float]]


def _edges(spec: Spec, stroke: tuple[float, float], duration_hint: float | None) -> tuple[np.ndarray, np.ndarray]:
    """Time-interval edges [s] and stroke-bin edges [m or rad] of the damage accumulators."""
    eq = spec.mission.equivalents
    horizon = duration_hint if duration_hint else 1e7  # [s] 115 days: intervals past it count in the totals only
    n = max(1, math.ceil(horizon / eq.time_interval))
    time_edges = np.arange(n + 1) * eq.time_interval
    return time_edges, np.linspace(stroke[0], stroke[1], eq.stroke_bins + 1)


def accumulate_profile(
    spec: Spec,
    ref: ProfileRef,
    stream: ProfileStream,
    stroke: tuple[float, float],
    progress: Callable[[int], None] | None = None,
    duration_hint: float | None = None,
) -> ProfileResult:
    """One streaming pass over a profile: every partial result of the module docstring.

    ``stroke`` [m or rad] is the range the damage is binned over (about zero deflection).
    """
    preload = spec.transmission.preload if spec.transmission and spec.transmission.preload else 0.0
    laws = damage_laws(spec)
    (fj, fk), (wj, wk) = laws
    time_edges, stroke_edges = _edges(spec, stroke, duration_hint)
    fat = fatigue.DamageAccumulator(time_edges, stroke_edges)
    wear = fatigue.DamageAccumulator(time_edges, stroke_edges)
    extremes = _Extremes()
    severe = _Severe()
    phases: dict[str, _PhaseTotals] = {}
    heat = None
    carry = None  # last sample of the previous chunk, for the per-phase trapezoids
    t_first = t_last = math.nan
    for c in stream:
        if heat is None:
            heat = _Thermal(stream.step)
            t_first = float(c.t[0])
        t_last = float(c.t[-1])
        t = c.t - t_first
        fat.add(t, c.x, c.v, c.load, preload, fj, fk)
        wear.add(t, c.x, c.v, c.load, preload, wj, wk)
        extremes.add(c)
        severe.add(c.a, c.load, c.v)
        heat.add(c.load)
        if c.phase is not None:
            carry = _phase_totals(phases, c, t, preload, laws, carry)
        if progress:
            progress(c.t.size)
    if heat is None:
        raise UsageError(f"profile {ref.id}: no samples")
    duration = t_last - t_first
    return ProfileResult(
        ref,
        stream,
        extremes,
        fat,
        wear,
        phases,
        heat,
        duration,
        {p: v.duration for p, v in phases.items()},
        severe,
        laws,
    )


def _damage_rates(speed, force, preload, j, k) -> np.ndarray:
    """Instantaneous damage rates F_side^j |V|^k, shape (2, n): side + then side - (paper eq 17, 18)."""
    plus, minus = fatigue.contact_loads(force, preload)
    return np.stack((plus**j, minus**j)) * np.abs(speed) ** k


def _phase_totals(phases, c, t, preload, laws, carry):
    """Damage and extremes per flight phase: each trapezoid interval goes to its start sample's phase."""
    rates_f = _damage_rates(c.v, c.load, preload, *laws[0])
    rates_w = _damage_rates(c.v, c.load, preload, *laws[1])
    tt, label, rf, rw = t, c.phase, rates_f, rates_w
    if carry is not None:
        t0, l0, f0, w0 = carry
        tt = np.concatenate(([t0], t))
        label = np.concatenate(([l0], c.phase))
        rf = np.concatenate((f0[:, None], rates_f), axis=1)
        rw = np.concatenate((w0[:, None], rates_w), axis=1)
    dt = np.diff(tt)
    for name in np.unique(label[:-1]) if tt.size > 1 else ():
        sel = label[:-1] == name
        p = phases.setdefault(str(name), _PhaseTotals())
        p.duration += float(dt[sel].sum())
        p.fatigue += 0.5 * (dt[sel] * (rf[:, :-1][:, sel] + rf[:, 1:][:, sel])).sum(axis=1)
        p.wear += 0.5 * (dt[sel] * (rw[:, :-1][:, sel] + rw[:, 1:][:, sel])).sum(axis=1)
    for name in np.unique(c.phase):
        sel = c.phase == name
        p = phases.setdefault(str(name), _PhaseTotals())
        p.max_force = max(p.max_force, float(np.max(np.abs(c.load[sel]))))
        p.max_speed = max(p.max_speed, float(np.max(np.abs(c.v[sel]))))
        p.max_acceleration = max(p.max_acceleration, float(np.max(np.abs(c.a[sel]))))
    return float(tt[-1]), label[-1], rf[:, -1].copy(), rw[:, -1].copy()
