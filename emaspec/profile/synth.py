"""A deterministic synthetic flight at the hinge: what ``emaspec synth`` writes.

It stands in for a recorded or simulated flight where none can be shared (the example
spec's profile), and gives tests profiles of any length. Assumptions, all stated here:

- phases and durations (at ``scale`` = 1): taxi 240 s, take-off 45 s, climb 720 s,
  cruise 2400 s, descent 720 s, approach 300 s, landing 60 s (75 min);
- dynamic pressure q [Pa] piecewise linear through the phases (taxi ~0.05 kPa, 3 kPa at
  rotation, up to 10 kPa in cruise, 3 kPa on approach) with 1 % turbulence in cruise;
- wing angle of attack alpha [rad] a constant per phase (0.12 rad at take-off and
  landing, 0.035 rad in cruise) plus 0.01 rad of slow noise (correlation time 30 s);
- deflection beta [rad]: a full control check during taxi, then per phase a turbulence
  response (first-order Gauss-Markov noise, correlation time 2 s, standard deviation
  0.5 deg in cruise up to 3 deg on approach) plus roll manoeuvres (half-sine pulses of
  5 s) whose rate and size grow from cruise to landing; clipped to 90 % of the hinge
  range and rate-limited to the hinge max_speed when the spec gives one;
- hinge moment T [N*m] by the spec's load model for the phase (eq 12), plus 1 % measurement
  noise. A phase the load model lacks gets a zero moment (there is nothing to compute it
  from, and inventing coefficients would hide the gap): ``missing_phases`` names them and
  ``emaspec synth`` warns, and ``check --deep`` warns on such a profile (EMA-MIS-004). The
  phases are kept so that the flight's timeline, and its taxi control check, stay whole.

Everything comes from one seeded numpy Generator (PCG64): the same seed gives the same
samples on every machine.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from emaspec.spec.model import Spec


@dataclass(frozen=True)
class Phase:
    name: str
    duration: float  # [s]
    q_start: float  # [Pa]
    q_end: float  # [Pa]
    alpha: float  # [rad]
    turbulence: float  # standard deviation of beta [rad]
    manoeuvre_every: float  # [s] between roll pulses; inf: none
    manoeuvre_size: float  # [rad]


PHASES = (
    Phase("taxi", 240.0, 0.0, 50.0, 0.0, math.radians(0.2), math.inf, 0.0),
    Phase("take-off", 45.0, 50.0, 3000.0, 0.12, math.radians(1.5), 20.0, math.radians(6.0)),
    Phase("climb", 720.0, 3000.0, 9000.0, 0.08, math.radians(1.0), 90.0, math.radians(8.0)),
    Phase("cruise", 2400.0, 9000.0, 10000.0, 0.035, math.radians(0.5), 300.0, math.radians(3.0)),
    Phase("descent", 720.0, 10000.0, 5000.0, 0.02, math.radians(1.0), 90.0, math.radians(8.0)),
    Phase("approach", 300.0, 5000.0, 3000.0, 0.10, math.radians(3.0), 30.0, math.radians(10.0)),
    Phase("landing", 60.0, 3000.0, 500.0, 0.12, math.radians(2.0), 15.0, math.radians(12.0)),
)


def missing_phases(model=None) -> tuple[str, ...]:
    """The synthetic flight's phases that the load model lacks (all of them without a model), in flight order."""
    known = model.phases if model is not None else frozenset()
    return tuple(p.name for p in PHASES if p.name not in known)


def synthetic_flight(
    spec: Spec, model=None, rate: float = 10.0, seed: int = 1, scale: float = 1.0
) -> dict[str, np.ndarray]:
    """Columns t [s], beta [rad], q [Pa], alpha [rad], moment [N*m], phase (str) at ``rate`` [Hz].

    ``model`` is the hinge load model (emaspec.analyses.load.LoadModel: ``phases`` and
    ``moment(phase, q, alpha, beta)``), or None for a zero moment. ``scale`` stretches every
    phase's duration (scale 100 gives a 125 h record for tests).
    """
    check_arguments(rate, seed, scale)
    rng = np.random.Generator(np.random.PCG64(seed))
    dt = 1.0 / rate
    lo, hi = _hinge_range(spec)
    centre, half = 0.5 * (lo + hi), 0.45 * (hi - lo)
    max_rate = (
        spec.limits.hinge.max_speed if spec.limits and spec.limits.hinge and spec.limits.hinge.max_speed else None
    )
    parts: dict[str, list] = {k: [] for k in ("beta", "q", "alpha", "phase")}
    for ph in PHASES:
        n = max(2, round(ph.duration * scale / dt))
        t = np.arange(n) * dt
        parts["q"].append(
            np.linspace(ph.q_start, ph.q_end, n)
            * (1 + (0.01 * _markov(rng, n, dt, 10.0) if ph.name == "cruise" else 0))
        )
        # alpha wanders by about 0.01 rad (gusts, weight): it lets a fit separate k_c from k_alpha
        parts["alpha"].append(ph.alpha + 0.01 * _markov(rng, n, dt, 30.0))
        beta = ph.turbulence * _markov(rng, n, dt, 2.0)
        if ph.name == "taxi":
            beta += _control_check(t, lo - centre, hi - centre)
        if math.isfinite(ph.manoeuvre_every):
            beta += _pulses(rng, t, ph.manoeuvre_every, ph.manoeuvre_size)
        parts["beta"].append(beta)
        parts["phase"].append(np.full(n, ph.name, dtype=object))
    beta = centre + np.clip(np.concatenate(parts["beta"]), -half, half)
    if max_rate:
        beta = _rate_limited(beta, max_rate * 0.95, dt)
    q = np.concatenate(parts["q"])
    alpha = np.concatenate(parts["alpha"])
    phase = np.concatenate(parts["phase"]).astype(str)
    moment = np.zeros_like(beta)
    known = model.phases if model is not None else frozenset()
    for name in np.unique(phase):
        if name in known:
            sel = phase == name
            moment[sel] = model.moment(str(name), q[sel], alpha[sel], beta[sel])
    if np.any(moment):
        moment += 0.01 * np.sqrt(np.mean(moment**2)) * rng.standard_normal(moment.size)
    t = np.arange(beta.size) * dt
    return {"t": t, "beta": beta, "q": q, "alpha": alpha, "moment": moment, "phase": phase}


# The flight is made whole in memory, about 200 bytes a sample at its peak (measured: 4.5 M
# samples, 0.9 GB): 10 M samples is 2 GB, a 125 h flight at 20 Hz. Rates past 100 kHz are
# no flight record's; a scale past 1000 is 52 days of flight.
MAX_SAMPLES = 10_000_000
RATE_RANGE = (1.0, 100_000.0)  # [Hz]
SCALE_RANGE = (0.01, 1000.0)  # [-]
SEED_RANGE = (0, 2**64 - 1)  # PCG64 takes a non-negative integer; 64 bits is all it draws from


def check_arguments(rate: float, seed: int, scale: float) -> None:
    """Refuse what the generator cannot make: each argument out of its range, or too many samples."""
    from emaspec.errors import UsageError

    for name, value, (low, high) in (("rate", rate, RATE_RANGE), ("scale", scale, SCALE_RANGE)):
        if not (isinstance(value, int | float) and math.isfinite(value) and low <= value <= high):
            raise UsageError(f"{name} must be a number from {low:g} to {high:g}, not {value!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or not SEED_RANGE[0] <= seed <= SEED_RANGE[1]:
        raise UsageError(f"seed must be an integer from 0 to 2**64 - 1, not {seed!r}")
    samples = sum(max(2, round(ph.duration * scale * rate)) for ph in PHASES)
    if samples > MAX_SAMPLES:
        raise UsageError(
            f"a flight of {samples} samples (rate {rate:g} Hz, scale {scale:g}) is more than the {MAX_SAMPLES}"
            " the generator holds in memory; lower the rate or the scale"
        )


def _hinge_range(spec: Spec) -> tuple[float, float]:
    if spec.limits and spec.limits.hinge and spec.limits.hinge.travel:
        return spec.limits.hinge.travel
    k = spec.kinematics
    mech = getattr(k, k.mechanism) if k else None
    if mech is not None and getattr(mech, "hinge_range", None):
        return mech.hinge_range
    return (-math.radians(20.0), math.radians(20.0))


def _markov(rng: np.random.Generator, n: int, dt: float, tau: float) -> np.ndarray:
    """Unit-variance first-order Gauss-Markov noise with correlation time tau [s] (exact discretisation)."""
    a = math.exp(-dt / tau)
    e = rng.standard_normal(n) * math.sqrt(1 - a * a)
    out = np.empty(n)
    x = rng.standard_normal()
    for i in range(n):  # a short sequential recurrence: at 10 Hz a flight is ~45 000 steps
        x = a * x + e[i]
        out[i] = x
    return out


def _pulses(rng: np.random.Generator, t: np.ndarray, every: float, size: float) -> np.ndarray:
    """Half-sine roll pulses of 5 s, of random sign and 50-100 % of ``size`` [rad], at random times."""
    out = np.zeros_like(t)
    start = rng.uniform(0, every)
    width = 5.0
    while start + width < t[-1]:
        amp = size * rng.uniform(0.5, 1.0) * rng.choice((-1.0, 1.0))
        sel = (t >= start) & (t < start + width)
        out[sel] += amp * np.sin(np.pi * (t[sel] - start) / width)
        start += every * rng.uniform(0.5, 1.5)
    return out


def _control_check(t: np.ndarray, low: float, high: float) -> np.ndarray:
    """The pre-flight control check: full deflection one way, the other, back to 0, over 40 s from t = 30 s."""
    knots_t = [0.0, 30.0, 40.0, 60.0, 70.0, t[-1] + 1.0]
    knots_b = [0.0, 0.0, 0.9 * high, 0.9 * low, 0.0, 0.0]
    return np.interp(t, knots_t, knots_b)


def _rate_limited(beta: np.ndarray, max_rate: float, dt: float) -> np.ndarray:
    step = max_rate * dt
    out = np.empty_like(beta)
    x = beta[0]
    for i, target in enumerate(beta):
        x += min(step, max(-step, target - x))
        out[i] = x
    return out


def write_flight(spec: Spec, path, model=None, rate: float = 10.0, seed: int = 1, scale: float = 1.0) -> int:
    """Write synthetic_flight() to ``path`` (.csv, .csv.gz or .parquet, written whole); the sample count.

    Angles are written in degrees (the column units a spec then states), rounded to 6
    significant digits so that the file is small and byte-identical across machines.
    """
    from pathlib import Path

    from emaspec.errors import UsageError
    from emaspec.profile.readers import write_csv, write_parquet

    cols = synthetic_flight(spec, model, rate, seed, scale)
    out = {
        "t": np.round(cols["t"], 6),
        "beta": _sig(np.degrees(cols["beta"])),
        "q": _sig(cols["q"]),
        "alpha": _sig(np.degrees(cols["alpha"])),
        "moment": _sig(cols["moment"]),
        "phase": cols["phase"],
    }
    path = Path(path)
    name = path.name.lower()
    if name.endswith((".csv", ".csv.gz")):
        write_csv(path, out)
    elif name.endswith(".parquet"):
        write_parquet(path, out)
    else:
        raise UsageError(f"{path}: write .csv, .csv.gz or .parquet")
    return int(out["t"].size)


def _sig(x: np.ndarray, digits: int = 6) -> np.ndarray:
    """Round to ``digits`` significant digits (zeros stay zeros)."""
    mag = np.where(x == 0, 0, np.floor(np.log10(np.abs(np.where(x == 0, 1, x)))))
    scale = 10.0 ** (digits - 1 - mag)
    return np.round(x * scale) / scale
