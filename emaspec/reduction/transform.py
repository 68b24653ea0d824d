"""Transform: a profile as a stream of actuator-frame chunks (read, filtered, carried through the kinematics).

For each chunk of a recorded profile, in sequence, with every state carried across the
chunk boundaries (so results do not depend on the chunk size):

1. read the columns scaled to SI (emaspec.reduction.read);
2. adapt (paper 4.1.2, 4.2.1): filter the position through the spec's saturated
   second-order model at the record's step, in the record's frame (emaspec.reduction.filter);
   recompute the hinge moment with the load model (eq 12) where the spec asks;
3. transform hinge -> actuator through the kinematics: x = L(beta) - L(0), V = lam beta_dot,
   a = lam beta_ddot + lam' beta_dot^2, F = T / lam.

The mechanism and the load model are handed in (``link``: an object with ``output``,
``ratio`` and ``ratio_slope`` of beta, emaspec.analyses.kinematics.Linkage; ``model``:
emaspec.analyses.load.LoadModel): the pipeline's lower stages import no analysis.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from emaspec.errors import UsageError
from emaspec.profile.readers.base import CHUNK_ROWS
from emaspec.profile.readers.validate import NO_LABEL
from emaspec.reduction.filter import Differences, dynamic_filter
from emaspec.reduction.read import raw_chunks
from emaspec.spec.model import ProfileRef, Spec


@dataclass(frozen=True)
class Chunk:
    """One chunk at the actuator: t [s], x [m or rad] about zero deflection, v, a, load F [N or N*m].

    ``beta`` [rad] is the hinge deflection where the record is at the hinge (else None);
    ``phase`` the flight-phase labels as codes (or None): ``phases.word(code)`` is the label of
    the record's ``phases`` (emaspec.profile.readers.validate.Phases), ``ProfileStream.phases``.
    """

    t: np.ndarray
    x: np.ndarray
    v: np.ndarray
    a: np.ndarray
    load: np.ndarray
    beta: np.ndarray | None
    phase: np.ndarray | None


@dataclass
class Change:
    """How much the adaptation changed the record: sums for RMS and maxima (mergeable)."""

    samples: int = 0
    position_sq: float = 0.0
    position_max: float = 0.0
    load_sq: float = 0.0
    load_max: float = 0.0
    position_ref_sq: float = 0.0
    load_ref_sq: float = 0.0

    def add(self, before_x, after_x, before_f, after_f) -> None:
        from emaspec.reduction.kernel import change_sums

        sums = np.array([0.0, 0.0, 0.0, 0.0, self.position_max, self.load_max])
        arrays = (np.ascontiguousarray(v, dtype=np.float64) for v in (before_x, after_x, before_f, after_f))
        change_sums(*arrays, sums)
        self.samples += before_x.size
        self.position_sq += float(sums[0])
        self.load_sq += float(sums[1])
        self.position_ref_sq += float(sums[2])
        self.load_ref_sq += float(sums[3])
        self.position_max, self.load_max = float(sums[4]), float(sums[5])

    def merge(self, other: Change) -> Change:
        """Both records' changes (sums add, the larger maxima win)."""
        return Change(
            self.samples + other.samples,
            self.position_sq + other.position_sq,
            max(self.position_max, other.position_max),
            self.load_sq + other.load_sq,
            max(self.load_max, other.load_max),
            self.position_ref_sq + other.position_ref_sq,
            self.load_ref_sq + other.load_ref_sq,
        )

    def summary(self) -> dict:
        n = max(self.samples, 1)
        rel = lambda sq, ref: math.sqrt(sq / ref) if ref > 0 else 0.0  # noqa: E731
        return {
            "position_rms": math.sqrt(self.position_sq / n),
            "position_max": self.position_max,
            "position_relative_rms": rel(self.position_sq, self.position_ref_sq),
            "load_rms": math.sqrt(self.load_sq / n),
            "load_max": self.load_max,
            "load_relative_rms": rel(self.load_sq, self.load_ref_sq),
        }


@dataclass
class ProfileStream:
    """Iterates a profile's actuator-frame chunks; ``change`` and the counters fill in as it goes.

    ``link`` is the mechanism (needed for a record at the hinge), ``model`` the load model
    (needed with ``adapt.load_model``), ``dynamics`` the DynamicsResult of the filter and
    ``limits`` its speed and acceleration limits (emaspec.analyses.verification.FilterLimits);
    ``allow_outside`` lets the data come from outside ``folder`` (emaspec.reduction.read).
    """

    spec: Spec
    ref: ProfileRef
    folder: Path
    chunk_rows: int = CHUNK_ROWS
    dynamics: object | None = None
    link: object | None = None
    model: object | None = None
    limits: object | None = None
    allow_outside: bool = False
    name: str | tuple[str, ...] | None = None  # the flight's file or segments, from ``folder``; default the profile's
    change: Change = field(default_factory=Change)
    filtered: bool = False
    filter: object | None = None  # the ProfileFilter used (its limits in the record's frame)
    samples: int = 0
    step: float = math.nan
    record: object | None = None  # the RecordStream read (emaspec.profile.readers.align): its stats, locate

    @property
    def phases(self):
        """The record's phase labels (validate.Phases): a chunk's ``phase`` codes index its ``words``."""
        return self.record.phases

    def __iter__(self) -> Iterator[Chunk]:
        spec, ref = self.spec, self.ref
        link = self.link if ref.at == "hinge" else None
        if ref.at == "hinge" and link is None:
            raise UsageError(f"profile {ref.id} is at the hinge: the spec needs kinematics to carry it to the actuator")
        if ref.adapt.load_model and not (ref.columns and ref.columns.q and ref.columns.alpha and ref.columns.phase):
            raise UsageError(f"profile {ref.id}: adapt.load_model needs the q, alpha and phase columns")
        if ref.adapt.load_model and self.model is None:
            raise UsageError(f"profile {ref.id}: adapt.load_model needs the spec's load section")
        zero = float(link.output(0.0)) if link is not None else 0.0
        ratio_at_zero = float(link.ratio(0.0)) if link is not None else None
        filt = None
        diff = Differences()
        if self.name is None:
            from emaspec.profile.record import flight_names

            self.name = flight_names(ref, self.folder)
        chunks = self.record = raw_chunks(spec, ref, self.folder, self.chunk_rows, self.allow_outside, self.name)
        for cols, after in _with_next(chunks):
            t, pos, load = cols["time"], cols["position"], cols["load"]
            if self.samples == 0:
                # the record's step (the mean of its first steps, or resample's): the speeds and the
                # filter work on it, so the rounding of the written times does not enter them
                self.step = chunks.step
                filt = dynamic_filter(spec, ref, self.dynamics, self.limits, ratio_at_zero, self.step)
                self.filtered, self.filter = filt is not None, filt
            self.samples += t.size
            if filt is not None:
                new_pos, rate, acc = filt(pos)
            else:
                new_pos = pos
                rate, acc = diff(pos, self.step, after)
            new_load = _recomputed_load(self.model, cols, new_pos, chunks.phases) if ref.adapt.load_model else load
            self.change.add(pos, new_pos, load, new_load)
            phase = cols.get("phase")
            if link is not None:
                x, v, a, f = _to_actuator(link, zero, new_pos, rate, acc, new_load)
                yield Chunk(t, x, v, a, f, new_pos, phase)
            else:
                yield Chunk(t, new_pos, rate, acc, new_load, None, phase)


def _with_next(chunks) -> Iterator[tuple[dict, np.ndarray | None]]:
    """Each chunk with the first three positions of the next one (None for the last): one chunk of look-ahead."""
    current = None
    for cols in chunks:
        if current is not None:
            yield current, cols["position"][:3]
        current = cols
    if current is not None:
        yield current, None


def _to_actuator(link, zero: float, beta, rate, acc, moment):
    """(x, V, a, F) at the actuator from beta [rad], its rate and acceleration and the hinge moment [N*m].

    x = L(beta) - L(0), V = lam beta_dot, a = lam beta_ddot + lam' beta_dot^2, F = T / lam
    (power conserved). A 3-bar goes through the compiled one-pass form
    (emaspec.reduction.kernel.three_bar); the other mechanisms through the link's functions.
    """
    bar = getattr(link, "three_bar", None)
    if bar is not None:
        from emaspec.reduction.kernel import three_bar

        args = [np.ascontiguousarray(v, dtype=np.float64) for v in (beta, rate, acc, moment)]
        out = [np.empty_like(args[0]) for _ in range(4)]
        three_bar(*args, bar.arm, bar.arm_angle, bar.pivot_x, bar.pivot_y, zero, *out)
        return tuple(out)
    lam = link.ratio(beta)
    dlam = link.ratio_slope(beta)
    return link.output(beta) - zero, lam * rate, lam * acc + dlam * rate**2, moment / lam


def _recomputed_load(model, cols: dict, beta: np.ndarray, phases) -> np.ndarray:
    """The hinge moment of the load model per phase; a phase the model lacks keeps the record's moment.

    ``cols["phase"]`` holds the record's label codes, ``phases.word(code)`` the label.
    """
    out = np.zeros_like(beta)
    known = model.phases
    codes = cols["phase"]
    for code in np.flatnonzero(np.bincount(codes - NO_LABEL)) + NO_LABEL:
        sel = codes == code
        name = phases.word(int(code))
        if name in known:
            out[sel] = model.moment(name, cols["q"][sel], cols["alpha"][sel], beta[sel])
        else:
            out[sel] = cols["load"][sel]
    return out
