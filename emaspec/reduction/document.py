"""Document: the reduced document of a mission (paper 4.4-4.6), with no raw sample.

From the merged partial results: per profile its provenance, adaptation, extremes,
damage (eq 17-18) and thermal figures (eq 20-22, with the rest time); over the life the
damage distribution over the stroke (fig 17), the equivalent sine with the same fatigue
damage, proven by running the same integrals on it, the thermal envelope over the
paper's parameter ranges (fig 22) and the equivalent stall step, proven by filtering it,
the severe points and the spec motor's feasible ratios over them (eq 19).
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from emaspec import __version__
from emaspec import reduced as doc
from emaspec.fileio import sha256_of
from emaspec.physics import architecture as arch
from emaspec.physics import fatigue, thermal
from emaspec.physics.rainflow import Rainflow
from emaspec.reduction.accumulate import DynamicLoadSums, ProfileResult, damage_laws
from emaspec.reduction.merge import Life
from emaspec.spec.model import Spec

THERMAL_POINTS = 500  # points of the thermal series in the document: enough for fig 22, far from raw
TIME_BINS = 200  # time intervals kept in the document a profile (capped series)
ENVELOPE_TAU = (600.0, 900.0, 1200.0)  # [s] paper 4.6.1: 10-20 min
ENVELOPE_KR = (0.25, 0.5, 1.0)  # paper 4.6.2: k_R in [1/4, 1]
ENVELOPE_KC = (0.25, 0.375, 0.5)  # k_C in [1/4, 1/2]


# ---- thermal (paper 4.6) --------------------------------------------------------------------


def thermal_models(spec: Spec) -> list[tuple[str, thermal.ThermalModel]]:
    """The spec's model first, then the envelope of the paper's ranges (fig 22)."""
    out = []
    th = spec.thermal
    if th is not None:
        if th.model == "one_body":
            out.append((f"spec one-body tau={th.time_constant:g} s", thermal.one_body(th.time_constant)))
        elif th.time_constant is not None:
            out.append(
                (
                    f"spec two-body tau={th.time_constant:g} s k_R={th.k_R:g} k_C={th.k_C:g}",
                    thermal.two_body(th.time_constant, th.k_R, th.k_C),
                )
            )
        else:
            out.append(("spec two-body R1 R2 C1 C2", thermal.two_body_rc(th.R1, th.R2, th.C1, th.C2)))
    for tau in ENVELOPE_TAU:
        out.append((f"one-body tau={tau:g} s", thermal.one_body(tau)))
        for kr in ENVELOPE_KR:
            for kc in ENVELOPE_KC:
                out.append((f"two-body tau={tau:g} s k_R={kr:g} k_C={kc:g}", thermal.two_body(tau, kr, kc)))
    return out


def rest_time(spec: Spec, duration: float) -> float:
    """On-ground rest after a flight [s]: the spec's rest_time, or rest_share of the flight (paper: +50 %)."""
    th = spec.thermal
    if th is not None and th.rest_time is not None:
        return th.rest_time
    share = th.rest_share if th is not None and th.rest_share is not None else 0.5
    return share * duration


def thermal_start(spec: Spec) -> str:
    """How each flight starts, "cold" or "periodic": the spec's ``thermal.start``, else periodic where a
    rest is stated, else cold.

    From cold, the peak comes during the flight and the rest after it only cools: a rest
    changes the overheat only when flights repeat, each starting from the state the last
    one and its rest left (the periodic state). A spec that states a rest means it to
    count, so the default follows it; ``start: cold`` with a rest is allowed, and flagged
    (EMA-THM-001).
    """
    th = spec.thermal
    if th is None:
        return "cold"
    if th.start is not None:
        return th.start
    return "periodic" if th.rest_time is not None or th.rest_share is not None else "cold"


def _thermal_peak(model, series, rest: float, periodic: bool = False, sink=None) -> tuple[float, float]:
    """Peak filtered F^2 [N^2] and its time [s] of a flight then its rest (see _thermal_peaks); ``sink``
    is handed the response at the block ends, a segment at a time, in order."""
    return _thermal_peaks([model], series, rest, periodic, sink)[0]


def _thermal_peaks(models, series, rest: float, periodic: bool = False, sink=None) -> list[tuple[float, float]]:
    """Each model's peak filtered F^2 [N^2] and its time [s] of a flight then its rest.

    ``series`` is (block means [N^2], block [s], last partial block [s] or None), filtered
    exactly for held block means (emaspec.physics.thermal.filter_block_means): every model in
    one compiled pass (block_means_states), or, for the one model whose response ``sink``
    takes, a segment of blocks at a time (the memory of a segment, not of the record). The
    rest is one zero block of its own length, exact too. From cold, or (periodic) from the
    state that repeated flights with their rest settle to, in closed form: the filter is
    linear and modal (each mode s_i obeys s <- a s + (1 - a) u on its own), so one cycle of
    length T (flight and rest) maps a start state x to x exp(-T/tau_i) + b_i, b_i the cycle's
    end state from cold; its fixed point is x_i = b_i / (1 - exp(-T/tau_i)).
    """
    means, block, last = series
    cycling = periodic and means.size

    def flight(starts, out):
        if out is None:
            states = thermal.block_means_states(models, means, block, starts, last)
        else:
            (model,) = models
            states = [_filtered(model, series, starts[0], out)]
        if rest > 0:
            states = [
                thermal.filter_block_means(m, np.zeros(1), rest, st)[1] for m, st in zip(models, states, strict=True)
            ]
        return states

    states = flight([thermal.initial_state(m) for m in models], None if cycling else sink)
    if cycling:
        cycle = block * (means.size - 1) + (last if last is not None else block) + max(rest, 0.0)
        starts = [
            thermal.FilterState(
                x=tuple(b / -math.expm1(-cycle / tau) for b, tau in zip(st.x, m.time_constants, strict=True))
            )
            for m, st in zip(models, states, strict=True)
        ]
        states = flight(starts, sink)
    return [(max(st.peak, 0.0), st.peak_time) for st in states]


def _filtered(model, series, start, sink=None):
    """The filter's state after a series of block means, the response handed to ``sink`` a segment at a time."""
    means, block, last = series
    state = start
    for y, state in thermal.filter_block_means_segments(model, means, block, start, last):  # noqa: B007
        if sink is not None:
            sink(y)
    return state


class _BlockEnds:
    """The end time [s] of each block of a thermal series from the record's start, as a sequence
    (computed by index, never the whole record's array): block (i + 1), the last block's end
    block (n - 1) + last when it is partial."""

    def __init__(self, series) -> None:
        means, self.block, self.last = series
        self.n = means.size

    def __len__(self) -> int:
        return self.n

    def __getitem__(self, i: int) -> float:
        return float(self.at(np.array([i]))[0])

    def at(self, i: np.ndarray) -> np.ndarray:
        t = self.block * (i + 1)
        if self.last is not None and self.n:
            t = np.where(i == self.n - 1, self.block * (self.n - 1) + self.last, t)
        return t


class _Decimated:
    """At most ``cap`` points of a series of ``n`` values fed in order, a segment at a time:
    block maxima (they keep the peak) at each block's first time."""

    def __init__(self, n: int, cap: int = doc.MAX_SERIES) -> None:
        self.size = 1 if n <= cap else math.ceil(n / cap)
        self.first = np.arange(0, n, self.size)  # the index of each block's first value
        self._maxima: list[np.ndarray] = []
        self._rest = np.zeros(0)

    def add(self, y: np.ndarray) -> None:
        if self._rest.size:
            y = np.concatenate((self._rest, y))
        whole = y.size // self.size * self.size
        if whole:
            self._maxima.append(y[:whole].reshape(-1, self.size).max(axis=1))
        self._rest = y[whole:].copy()

    def values(self) -> list:
        parts = self._maxima + ([np.array([self._rest.max()])] if self._rest.size else [])
        return np.concatenate(parts).tolist() if parts else []


def _step_series(model, f_eq: float, duration: float, ends: _BlockEnds) -> tuple[list, list]:
    """The stall step's filtered F^2 [N^2] in closed form (on for ``duration`` [s], then off, by
    superposition) at the block ends and at the step's own end, decimated as the series is."""
    n = len(ends)
    p = bisect.bisect_left(ends, duration)
    inserted = not (p < n and ends[p] == duration)
    size = n + inserted
    grid = _Decimated(size, THERMAL_POINTS)

    def times(i: np.ndarray) -> np.ndarray:
        if not inserted:
            return ends.at(i)
        return np.where(i < p, ends.at(i), np.where(i == p, duration, ends.at(i - 1)))

    for lo in range(0, size, thermal.SEGMENT):
        t = times(np.arange(lo, min(lo + thermal.SEGMENT, size)))
        grid.add(f_eq * f_eq * (thermal.step_response(model, t) - thermal.step_response(model, t - duration)))
    return times(grid.first).tolist(), grid.values()


# ---- the document --------------------------------------------------------------------------


def _damage_model(acc_result, j, k) -> doc.Damage:
    return doc.Damage(j=j, k=k, q_plus=acc_result.q_plus, q_minus=acc_result.q_minus)


def _time_distribution(ref_id: str, result) -> doc.TimeDistribution:
    q = result.q_plus_time + result.q_minus_time
    edges = result.time_edges
    last = int(np.nonzero(q)[0][-1]) + 1 if np.any(q) else 1
    q, edges = q[:last], edges[: last + 1]
    if q.size > TIME_BINS:
        group = math.ceil(q.size / TIME_BINS)
        n = math.ceil(q.size / group)
        padded = np.zeros(n * group)
        padded[: q.size] = q
        q = padded.reshape(n, group).sum(axis=1)
        edges = np.append(edges[::group][:n], edges[min(n * group, edges.size - 1)])
    return doc.TimeDistribution(id=ref_id, edges=edges.tolist(), fatigue=q.tolist())


@dataclass
class FileThermal:
    """A file's thermal figures (paper 4.6), computed where the file was reduced (its blocks then go).

    ``peaks`` (model name, peak filtered F^2 [N^2], its time [s]) for every model of
    thermal_models(), the spec's first; ``used`` how many of them the equivalent step and fig
    22 take (the spec's alone, or all for the envelope); ``steps`` the equivalent stall load
    [N or N*m] of each used model over ``duration`` [s] (0 without a duration).
    """

    peaks: list[tuple[str, float, float]]
    used: int
    rest: float
    start: str
    sum_sq: float
    samples: int
    duration: float
    duration_source: str
    steps: list[float]
    block: float


def file_thermal(spec: Spec, r: ProfileResult) -> FileThermal:
    """The thermal figures of one file's partial results (its heat blocks, rest and step duration)."""
    models = thermal_models(spec)
    series = r.heat.series()
    rest = rest_time(spec, r.duration)
    start = thermal_start(spec)
    found = _thermal_peaks([m for _, m in models], series, rest, start == "periodic")
    peaks = [(name, *p) for (name, _), p in zip(models, found, strict=True)]
    eq = spec.mission.equivalents
    used = len(models) if spec.thermal is None or eq.thermal_model == "envelope" else 1
    duration, source = _step_duration(spec, r)
    steps = [thermal.equivalent_step(models[i][1], peaks[i][1], duration) if duration > 0 else 0.0 for i in range(used)]
    block = r.heat.per_block * r.heat.step
    return FileThermal(peaks, used, rest, start, r.heat.sum_sq, r.heat.samples, duration, source, steps, block)


def worst_thermal(figures: list[FileThermal]) -> FileThermal:
    """A profile of several files: its plain RMS over all of them, every peak its worst file's."""
    worst = max(figures, key=lambda f: f.peaks[0][1])  # the first of equals: the spec model's worst file
    peaks = [max((f.peaks[i] for f in figures), key=lambda p: p[1]) for i in range(len(worst.peaks))]
    return FileThermal(
        peaks,
        worst.used,
        worst.rest,
        worst.start,
        sum(f.sum_sq for f in figures),
        sum(f.samples for f in figures),
        worst.duration,
        worst.duration_source,
        [max(f.steps[i] for f in figures) for i in range(worst.used)],
        max(f.block for f in figures),
    )


@dataclass
class ThermalPick:
    """Over every file of the mission: the worst overheat (fig 22, kept with that file's blocks) and the
    governing equivalent stall step (the largest of every file's and used model's)."""

    worst: tuple | None = None  # (peak [N^2], model index, profile id, heat blocks)
    governing: tuple | None = None  # (F_eq, model index, peak, duration, source)

    def add(self, r: ProfileResult) -> None:
        t = r.thermal
        top = max(range(t.used), key=lambda i: t.peaks[i][1])
        if self.worst is None or t.peaks[top][1] > self.worst[0]:
            self.worst = (t.peaks[top][1], top, r.ref.id, r.heat)
        for i, f_eq in enumerate(t.steps):
            if t.duration > 0 and (self.governing is None or f_eq > self.governing[0]):
                self.governing = (f_eq, i, t.peaks[i][1], t.duration, t.duration_source)


def _profile_reduction(spec: Spec, folder: Path, r: ProfileResult, laws) -> doc.ProfileReduction:
    """One profile (its files merged) as a document entry."""
    fatigue_law, wear_law = laws
    t = r.thermal
    spec_peak = t.peaks[0] if spec.thermal else None
    env = max(t.peaks, key=lambda p: p[1])
    rms_filtered = thermal.filtered_rms((spec_peak or env)[1])
    ext = r.extremes
    power = doc.Power(
        peak=arch.peak_power(ext.force.value, ext.speed.value),
        nominal=arch.nominal_power(rms_filtered, ext.speed.value),
        rate=arch.power_rate(ext.accel.value, ext.force.value),
    )
    fat_r, wear_r = r.fatigue.result(), r.wear.result()
    return doc.ProfileReduction(
        id=r.ref.id,
        provenance=doc.Provenance(
            id=r.ref.id,
            file=r.name,
            sha256=r.sha256,
            samples=r.stream.samples,
            step=r.stream.step,
            duration=r.duration,
            count=r.count,
            at=r.ref.at,
            resampled=r.ref.resample is not None,
            files=list(r.files[: doc.MAX_SERIES]),
            reading=r.reading,
            segments=list(r.segments[: doc.MAX_SERIES]),
        ),
        adaptation=doc.Adaptation(
            dynamics_filtered=r.stream.filtered,
            load_recomputed=r.ref.adapt.load_model,
            dynamic_filter=r.stream.dynamic_filter,
            **r.stream.change.summary(),
        ),
        extremes=ext.model(),
        fatigue=_damage_model(fat_r, *fatigue_law),
        wear=_damage_model(wear_r, *wear_law),
        phases=[
            doc.PhaseFigures(
                phase=name,
                duration=p.duration,
                fatigue=doc.Damage(
                    j=fatigue_law[0], k=fatigue_law[1], q_plus=float(p.fatigue[0]), q_minus=float(p.fatigue[1])
                ),
                wear=doc.Damage(j=wear_law[0], k=wear_law[1], q_plus=float(p.wear[0]), q_minus=float(p.wear[1])),
                max_force=p.max_force,
                max_speed=p.max_speed,
                max_acceleration=p.max_acceleration,
                dynamic_load=_dynamic_load(spec, DynamicLoadSums(p.cube, p.distance)),
                cycles=_cycles(spec, p.load_cycles, p.stroke_cycles),
            )
            for name, p in sorted(r.phases.items())
        ],
        thermal=doc.ThermalFigures(
            rms_plain=math.sqrt(t.sum_sq / max(t.samples, 1)),
            rms_filtered=rms_filtered,
            peak_time=(spec_peak or env)[2],
            rest_time=t.rest,
            start=t.start,
            envelope_rms_filtered=thermal.filtered_rms(env[1]),
            envelope_model=env[0],
        ),
        power=power,
        dynamic_load=_dynamic_load(spec, r.dynamic_load),
        cycles=_cycles(spec, r.load_cycles, r.stroke_cycles),
    )


def reduced_document(
    spec: Spec, spec_file: Path, entries: list[ProfileResult], life: Life, pick: ThermalPick, van_de_straete=None
) -> doc.ReducedDocument:
    """The reduced document: ``entries`` each profile's files merged (emaspec.reduction.merge),
    ``life`` every file times its count, ``pick`` the worst overheat and the governing stall step,
    ``van_de_straete`` the spec motor's feasible ratios over the severe points
    (emaspec.analyses.architecture.VanDeStraete), or None."""
    folder = spec_file.parent
    eq = spec.mission.equivalents
    preload = spec.transmission.preload if spec.transmission and spec.transmission.preload else 0.0
    models = thermal_models(spec)
    laws = damage_laws(spec)
    fatigue_law, wear_law = laws
    profiles = [_profile_reduction(spec, folder, r, laws) for r in entries]
    life_ext = life.extremes
    fat_life, wear_life = life.fatigue.result(), life.wear.result()
    distribution = doc.Distribution(
        edges=fat_life.stroke_edges.tolist(),
        fatigue=(fat_life.q_plus_stroke + fat_life.q_minus_stroke).tolist(),
        wear=(wear_life.q_plus_stroke + wear_life.q_minus_stroke).tolist(),
    )
    sine, two_level = _equivalent_sine(spec, fat_life, life_ext, preload, eq, fatigue_law)
    governing = None
    if pick.governing is not None:
        f_eq, i, peak, duration, source = pick.governing
        governing = (f_eq, models[i][0], models[i][1], peak, duration, source)
    step = _equivalent_step_model(governing, life_ext) if governing else None
    series = None
    if pick.worst is not None:
        _, i, who, heat = pick.worst
        s = heat.series()
        ends = _BlockEnds(s)
        flight = _Decimated(len(ends), THERMAL_POINTS)
        _thermal_peak(models[i][1], s, 0.0, sink=flight.add)
        t, yy = ends.at(flight.first).tolist(), flight.values()
        extra = {}
        if governing is not None:
            f_eq, name, model, _, duration, _ = governing
            st, sy = _step_series(model, f_eq, duration, ends)
            extra = {"step_model": name, "step_time": st, "step_filtered_square_load": sy}
        series = doc.ThermalSeries(id=who, model=models[i][0], time=t, filtered_square_load=yy, **extra)
    severe, vds = _severe_points(life, van_de_straete)
    mission = doc.MissionReduction(
        life_count=life.count,
        fatigue=_damage_model(fat_life, *fatigue_law),
        wear=_damage_model(wear_life, *wear_law),
        extremes=life_ext.model(),
        distribution=distribution,
        time_distributions=[_time_distribution(r.ref.id, r.fatigue.result()) for r in entries],
        equivalent_sine=sine,
        equivalent_two_level=two_level,
        equivalent_step=step,
        thermal_series=series,
        severe_points=severe,
        van_de_straete=vds,
        dynamic_load=_dynamic_load(spec, life.dynamic_load),
        cycles=_cycles(spec, life.load_cycles, life.stroke_cycles),
        junction=_junction(life.junction),
    )
    rotary = spec.actuator.motion == "rotary"
    return doc.ReducedDocument(
        emaspec_version=__version__,
        spec={"file": spec_file.name, "id": spec.actuator.id, "sha256": sha256_of(spec_file)},
        position_unit="rad" if rotary else "m",
        load_unit="N*m" if rotary else "N",
        settings={
            "damage_share": eq.damage_share,
            "sine_frequency": eq.sine_frequency,
            "sine_load_share": eq.sine_load_share,
            "time_interval": eq.time_interval,
            "stroke_bins": eq.stroke_bins,
            "preload": preload,
            "thermal_block": max(r.thermal.block for r in entries),
            "thermal_model": models[0][0] if spec.thermal else None,
            "step_thermal_model": "spec" if spec.thermal is not None and eq.thermal_model == "spec" else "envelope",
            **_spectrum_settings(eq),
        },
        profiles=profiles,
        mission=mission,
    )


def _step_duration(spec: Spec, r: ProfileResult) -> tuple[float, str]:
    eq = spec.mission.equivalents
    if eq.step_duration is not None:
        return eq.step_duration, "stated"
    if eq.step_phase and eq.step_phase in r.phase_time:
        return r.phase_time[eq.step_phase], eq.step_phase
    return r.duration, "whole flight"


def _equivalent_sine(spec, fat_life, extremes, preload, eq, law):
    """(the equivalent sine, the two-level profile or None), each with its proof (paper 4.4.2).

    The sine's amplitude gives its own band the mission's half-width h (a sine's damage is
    uniform over its stroke for k = 1: A = h / share), but never more than the stroke the
    mission used, [low, high]: the sine stays inside it (its centre moved in where needed).
    Where even the full-stroke sine's band misses the mission's by more than a stroke bin,
    the sine says so and the two end sines (emaspec.physics.fatigue.end_sine_amplitude)
    are the profile that matches.
    """
    per_bin = fat_life.q_plus_stroke + fat_life.q_minus_stroke
    if not np.any(per_bin > 0):
        return None, None
    edges = fat_life.stroke_edges
    centre, half = fatigue.damage_band(edges, per_bin, eq.damage_share)
    side = "plus" if fat_life.q_plus >= fat_life.q_minus else "minus"
    target = max(fat_life.q_plus, fat_life.q_minus)
    load = eq.sine_load_share * extremes.force.value * (1.0 if side == "plus" else -1.0)
    low, high = extremes.low, extremes.high
    half_stroke = 0.5 * (high - low)
    amplitude = min(fatigue.sine_amplitude_for_band(half, eq.damage_share), half_stroke)
    band_centre = centre
    centre = min(max(centre, low + amplitude), high - amplitude)  # inside the stroke used
    bin_width = float(np.max(np.diff(edges)))

    def proven(levels):  # [(centre, amplitude, cycles)] -> doc.Proof
        obtained, band = _prove_levels(levels, eq.sine_frequency, load, preload, edges, eq, side, law)
        return doc.Proof(
            target=target,
            obtained=obtained,
            ratio=obtained / target,
            band_target=[band_centre, half],
            band_obtained=band,
        )

    cycles = fatigue.equivalent_sine_cycles(target, amplitude, eq.sine_frequency, load, preload, *law)
    proof = proven([(centre, amplitude, cycles)])
    matched = proof.band_obtained[1] >= half - bin_width
    note, two_level = "", None
    if not matched and not 0.5 <= eq.damage_share < 1.0:
        note = (
            f"No sine inside the stroke the mission used matches its damage band, and the two-level profile needs "
            f"a damage_share from 50 % to under 100 % (it is {100 * eq.damage_share:g} %)."
        )
    elif not matched:
        mid = 0.5 * (low + high)
        a = max(fatigue.end_sine_amplitude(half_stroke, half, eq.damage_share), 0.5 * bin_width)
        a = min(a, 0.5 * half_stroke)
        n = fatigue.equivalent_sine_cycles(target, a, eq.sine_frequency, load, preload, *law)
        levels = [(mid - (half_stroke - a), a, 0.5 * n), (mid + (half_stroke - a), a, 0.5 * n)]
        two_level = doc.EquivalentTwoLevel(
            levels=[doc.SineLevel(centre=c, amplitude=x, cycles=k) for c, x, k in levels],
            frequency=eq.sine_frequency,
            load=load,
            cycles=n,
            side=side,
            proof=proven(levels),
        )
        unit = "rad" if spec.actuator.motion == "rotary" else "m"
        note = (
            f"No sine inside the stroke the mission used matches its damage band: the band holding "
            f"{100 * eq.damage_share:g} % of the damage is {half:.4g} {unit} either side of its centre, a sine's at "
            f"most {eq.damage_share:g} times its amplitude ({proof.band_obtained[1]:.4g} {unit} at the full stroke); "
            f"the two-level profile matches it."
        )
    return (
        doc.EquivalentSine(
            centre=centre,
            amplitude=amplitude,
            half_stroke_share=amplitude / half_stroke if half_stroke > 0 else 0.0,
            frequency=eq.sine_frequency,
            load=load,
            cycles=cycles,
            side=side,
            proof=proof,
            band_matched=matched,
            note=note,
        ),
        two_level,
    )


def _prove_levels(levels, frequency, load, preload, stroke_edges, eq, side, law):
    """Run the damage integrals on one sampled cycle of each sine level, scaled by its cycles.

    Returns (the damage on ``side``, [centre, half-width] of its damage_share band).
    """
    n = 20000  # samples a cycle: trapezoid error ~ (2 pi / n)^2 / 12 ~ 1e-8
    period = 1.0 / frequency
    t = np.linspace(0.0, period, n + 1)
    w = 2 * math.pi * frequency
    obtained, per_bin = 0.0, 0.0
    for centre, amplitude, cycles in levels:
        acc = fatigue.DamageAccumulator(np.array([0.0, period]), stroke_edges)
        acc.add(
            t, centre + amplitude * np.sin(w * t), amplitude * w * np.cos(w * t), np.full_like(t, load), preload, *law
        )
        res = acc.result()
        obtained += (res.q_plus if side == "plus" else res.q_minus) * cycles
        per_bin = per_bin + (res.q_plus_stroke + res.q_minus_stroke) * cycles
    return obtained, list(fatigue.damage_band(stroke_edges, per_bin, eq.damage_share))


def _equivalent_step_model(governing, extremes) -> doc.EquivalentStep:
    """The stall step of the governing model, proven by filtering it (held for its duration, from cold)."""
    f_eq, name, model, peak, duration, source = governing
    # held for its duration from cold: one block, filtered exactly
    _, state = thermal.filter_block_means(model, np.array([f_eq * f_eq]), duration, thermal.initial_state(model))
    ok_peak = state.peak
    return doc.EquivalentStep(
        load=f_eq,
        share_of_max=f_eq / extremes.force.value if extremes.force.value > 0 else 0.0,
        duration=duration,
        duration_source=source,
        governing_model=name,
        proof=doc.Proof(target=peak, obtained=ok_peak, ratio=ok_peak / peak if peak > 0 else 1.0),
    )


def _severe_points(life: Life, van_de_straete):
    """The severe points and the spec motor's feasible ratios over them, as document entries."""
    a, f, v, who = life.severe_points()
    points = doc.SeverePoints(acceleration=a.tolist(), force=f.tolist(), speed=v.tolist(), profile=list(who))
    vds = None
    if van_de_straete is not None:
        rng = van_de_straete.ratio_range
        vds = doc.MissionVanDeStraete(
            ratio_range=None if rng is None else [float(x) for x in rng],
            least_torque_ratio=van_de_straete.best_ratio,
            least_peak_torque=van_de_straete.best_torque,
        )
    return points, vds


def _dynamic_load(spec: Spec, sums: DynamicLoadSums) -> doc.DynamicLoad | None:
    """F_RMC = (int |F|^3 |V| dt / int |V| dt)^(1/3) [N or N*m], and the rating it implies (doc.DynamicLoad)."""
    if not sums.distance > 0.0:
        return None
    f_rmc = (sums.cube / sums.distance) ** (1.0 / 3.0)
    lead = spec.transmission.screw_pitch if spec.transmission and spec.transmission.screw_pitch else None
    lead = lead or spec.architecture.screw_pitch
    if spec.actuator.motion == "rotary":
        return doc.DynamicLoad(f_rmc=f_rmc, distance=sums.distance, revolutions=sums.distance / (2.0 * math.pi))
    if lead is None:  # no screw lead stated: the distance cannot be counted in turns
        return doc.DynamicLoad(f_rmc=f_rmc, distance=sums.distance)
    turns = sums.distance / lead
    return doc.DynamicLoad(
        f_rmc=f_rmc, distance=sums.distance, revolutions=turns, rating=f_rmc * (turns / 1e6) ** (1.0 / 3.0)
    )


def _spectrum_settings(eq) -> dict:
    """The load-spectrum settings the spec states (none: the settings as before them, the same bytes)."""
    out = {}
    stated = {
        what: b.model_dump(exclude_defaults=True)
        for what, b in (("load", eq.rainflow.load), ("stroke", eq.rainflow.stroke))
    }
    if any(stated.values()):
        out["rainflow"] = {k: v for k, v in stated.items() if v}
    if eq.sn_curve is not None:
        out["sn_curve"] = eq.sn_curve.model_dump()
    return out


JUNCTION_CLASSES = 12  # the document's table of the largest junction cycle classes


def _junction(count) -> doc.JunctionCycles | None:
    """The junction count over the life as its document entry (the residue ended as half cycles)."""
    if count is None:
        return None
    count = count.final()
    rows = count.classes()[:JUNCTION_CLASSES]
    return doc.JunctionCycles(
        model=count.model.model,
        damage=count.damage,
        cycles=count.cycles,
        highest=count.highest,
        coolant=count.model.coolant,
        classes=[doc.JunctionClass(swing=a, mean=b, cycles=n, heating_time=t) for a, b, n, t in rows],
    )


def _cycle_count(count: Rainflow) -> doc.CycleCount:
    """A count as its document entry (``count`` final: the residue counted as half cycles)."""
    _, spectrum = count.spectrum()
    i, j = np.nonzero(count.hist)
    return doc.CycleCount(
        width=count.width,
        range_edges=count.range_edges().tolist(),
        mean_edges=count.mean_edges().tolist(),
        cells=[[float(a), float(b), float(count.hist[a, b])] for a, b in zip(i, j, strict=True)],
        cycles=float(count.hist.sum()),
        spectrum=spectrum.tolist(),
    )


def _cycles(spec: Spec, load: Rainflow | None, stroke: Rainflow | None) -> doc.Cycles | None:
    """Rainflow counts of load and stroke as document entries (the history ended: residues as half
    cycles), with the load spectrum's figures the spec asks for; None without any sample."""
    if load is None or stroke is None:
        return None
    load, stroke = load.final(), stroke.final()
    eq = spec.mission.equivalents
    asked = eq.equivalent_loads or ()
    loads = [
        doc.EquivalentLoadFigure(
            exponent=e.exponent,
            cycles=float(e.cycles),
            load=fatigue.damage_equivalent_load(float(load.sums[k]), e.exponent, e.cycles),
        )
        for k, e in enumerate(asked)
    ]
    miner = None
    if eq.sn_curve is not None:
        c = eq.sn_curve
        above, below = float(load.sums[len(asked)]), float(load.sums[len(asked) + 1])
        d_above = fatigue.miner_damage(above, 0.0, c.knee_range, c.knee_cycles, c.exponent, c.exponent_below)
        damage = fatigue.miner_damage(above, below, c.knee_range, c.knee_cycles, c.exponent, c.exponent_below)
        miner = doc.MinerDamage(damage=damage, above_knee=d_above / damage if damage > 0.0 else 0.0)
    return doc.Cycles(load=_cycle_count(load), stroke=_cycle_count(stroke), equivalent_loads=loads, miner=miner)
