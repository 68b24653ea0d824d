"""The motor's thermal filter (paper section 4.6): copper losses through a one- or two-body model.

The Joule losses are proportional to the square of the load, P_J ∝ F^2, so the motor's
temperature rise is F^2(t) [N^2] passed through the normalised thermal model G(p), G(0) = 1:

    one body (eq 21)   G(p) = 1 / (1 + tau p),                tau = R_th C_th
    two bodies (eq 22) G(p) = (1 + b1 p) / (1 + a1 p + a2 p^2), from the circuit of fig 21

The filter's output F^2_filtered(t) [N^2] is a temperature rise expressed as the steady
square load that would give it. Its maximum over the mission is the square of the "RMS load"
that sizes the motor (paper 4.5: P_n = F_rms V_max, F_rms the maximum filtered square load).

The two-body circuit (fig 21): a heat source P [W] into the copper node (capacity C1 [J/K]),
the copper-to-iron resistance R1 [K/W], the iron node (capacity C2 [J/K]) and the iron-to-air
resistance R2 [K/W] to ambient. With T1, T2 [K] the copper and iron temperature rises:

    C1 T1' = P - (T1 - T2)/R1
    C2 T2' = (T1 - T2)/R1 - T2/R2

Derivation (Laplace, zero initial state): the iron row gives T2 = T1 R2 / (R1 R2 C2 p + R1 + R2);
into the copper row times R1, (R1 C1 p + 1) T1 - T2 = R1 P, then multiplying out and dividing by R1

    T1 / P = (R1 + R2) (1 + b1 p) / (1 + a1 p + a2 p^2),
    b1 = R1 R2 C2 / (R1 + R2),  a1 = (R1 + R2) C1 + R2 C2,  a2 = R1 R2 C1 C2.

The same zero read off the network: T1/P is the copper's driving-point impedance, 1/(C1 p) in
parallel with the branch R1 + R2 || 1/(C2 p), whose zero is the branch's, at b1 = (R1 || R2) C2.
Normalised by (R1 + R2) P, and with k_R = R1/R2, k_C = C1/C2, tau = (R1 + R2)(C1 + C2):

    b1 = tau k_R / ((1 + k_R)^2 (1 + k_C))
    a1 = tau (k_R k_C + k_C + 1) / ((1 + k_R)(1 + k_C))
    a2 = tau^2 k_R k_C / ((1 + k_R)^2 (1 + k_C)^2)

Only tau, k_R and k_C matter: scaling every R by s and every C by 1/s leaves G unchanged.

Against the paper's eq 22 as converted (paper_eq22_transfer): a1 and a2 agree. The numerator
differs: the paper's reads tau / (k_R (1 + 1/k_R)^2 (1 + 1/k_C)) = tau k_R k_C / ((1 + k_R)^2 (1 + k_C)),
k_C times the circuit's, i.e. (R1 || R2) C1 where the circuit gives (R1 || R2) C2; "(1 + 1/k_C)"
should read "(1 + k_C)". The physics decides it: at t = 0+ the iron is still cold, all the heat
goes into the copper, so T1' = P / C1 and the normalised step response starts with the slope
b1 / a2 = 1 / ((R1 + R2) C1); the converted eq 22 gives 1 / ((R1 + R2) C2). Likewise with C1 -> 0
the copper must follow T1 = T2 + R1 P, a jump of R1/(R1 + R2) at a step, which b1 = (R1 || R2) C2
gives and the paper's (R1 || R2) C1 -> 0 does not. The two agree only at k_C = 1.

Modal (Foster) form, used by the filter: the poles of an RC network are real, negative and
distinct (a1^2 - 4 a2 >= (R2 C1)^2 > 0), and a driving-point impedance of an RC network has
positive residues, so G(p) = w1 / (1 + tau1 p) + w2 / (1 + tau2 p) with tau1 > b1 > tau2 > 0
and w1, w2 > 0, w1 + w2 = G(0) = 1: the two-body filter is two one-body filters in parallel.
The filter's state is the pair of modal outputs; its unit-step response 1 - sum w_i exp(-t/tau_i)
rises monotonically (impulse response sum (w_i/tau_i) exp(-t/tau_i) > 0).

Discretisation: first-order hold (the load record is taken as linear between samples), solved
exactly per sampling step. Why FOH and not ZOH: a mission profile is a record of a continuous
signal; linear interpolation reconstructs it to O(dt^2), so the filter converges as O(dt^2) to
the continuous answer, where a held sample (ZOH) is off by half a step, O(dt). The recurrence is
exact for its interpolant, so splitting the record into chunks changes nothing but rounding:
the state carries the modal outputs and the last input sample across chunk boundaries.
A jump of the load between two samples is seen as a ramp over one step: sample a stepped
record with dt well below the fast time constant (time_constants[-1]).

No merge_peak: a chunk filtered from rest cannot be combined with another afterwards by its
peak alone (the output of the second chunk depends on the first one's state), so merging two
states' peaks has no meaning for a split signal; sequential chunks carry the state instead.

Pure functions, SI units, numpy only, no I/O.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

# Below this z = dt/tau the FOH gains are summed from their Taylor series: the closed forms
# lose ~2/z of their digits to cancellation there (1e-14 at z = 0.1); 14 terms of the series
# leave a remainder below z^15/16! < 1e-28 for z < 0.1.
_SERIES_BELOW = 0.1
_SERIES_TERMS = 14

# Block length of the vectorised recurrence: each block is one L x L lower-triangular matrix
# product (L multiply-adds a sample, BLAS speed) with every coefficient a^(j-i) <= 1, so the
# scheme is stable for any dt/tau, unlike a cumulative product of a^-k.
_BLOCK = 64

# Chunks at most this long go through a plain Python loop: for a handful of samples the
# numpy call overhead costs more than the arithmetic.
_LOOP_BELOW = 8

# Long records are filtered in segments of this many samples (1024 blocks, 0.5 MB a temporary):
# the temporaries stay in cache instead of allocating and faulting in whole-record arrays.
_SEGMENT = 1 << 16


# ---- the two-body circuit and its transfer function (paper fig 21, eq 22) ------------------------


def _check_positive(**values: float) -> None:
    for name, v in values.items():
        if not (math.isfinite(v) and v > 0.0):
            raise ValueError(f"{name} must be positive and finite, got {v}")


def two_body_from_ratios(tau: float, k_R: float, k_C: float) -> tuple[float, float, float, float]:
    """(R1, R2, C1, C2) of the fig 21 circuit for tau [s], k_R = R1/R2 [-], k_C = C1/C2 [-] (paper eq 22).

    Normalised so that R1 + R2 = 1 [K/W] and hence C1 + C2 = tau [J/K]: the normalised filter
    depends on tau, k_R and k_C only (the resistance scale cancels), so the scale is free.
    R1 = k_R/(1 + k_R), R2 = 1/(1 + k_R), C1 = tau k_C/(1 + k_C), C2 = tau/(1 + k_C).
    """
    _check_positive(tau=tau, k_R=k_R, k_C=k_C)
    return k_R / (1.0 + k_R), 1.0 / (1.0 + k_R), tau * k_C / (1.0 + k_C), tau / (1.0 + k_C)


def ratios_from_two_body(R1: float, R2: float, C1: float, C2: float) -> tuple[float, float, float]:
    """(tau [s], k_R [-], k_C [-]) of the fig 21 circuit, R1, R2 [K/W], C1, C2 [J/K] (paper eq 22).

    tau = (R1 + R2)(C1 + C2), k_R = R1/R2, k_C = C1/C2.
    """
    _check_positive(R1=R1, R2=R2, C1=C1, C2=C2)
    return (R1 + R2) * (C1 + C2), R1 / R2, C1 / C2


def two_body_transfer(tau: float, k_R: float, k_C: float) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Numerator and denominator coefficients of the normalised two-body G(p), ascending powers of p.

    tau [s], k_R, k_C [-]; returns ((1, b1), (1, a1, a2)), b1 and a1 [s], a2 [s^2], from the
    circuit (module docstring): b1 = tau k_R / ((1 + k_R)^2 (1 + k_C)), a1 = tau (k_R k_C + k_C + 1)
    / ((1 + k_R)(1 + k_C)), a2 = tau^2 k_R k_C / ((1 + k_R)^2 (1 + k_C)^2). Eq 22 corrected.
    """
    _check_positive(tau=tau, k_R=k_R, k_C=k_C)
    r, c = 1.0 + k_R, 1.0 + k_C
    b1 = tau * k_R / (r * r * c)
    a1 = tau * (k_R * k_C + k_C + 1.0) / (r * c)
    a2 = tau * tau * k_R * k_C / (r * r * c * c)
    return (1.0, b1), (1.0, a1, a2)


def paper_eq22_transfer(tau: float, k_R: float, k_C: float) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Eq 22 exactly as the converted paper writes it, ascending powers of p; for comparison only.

    tau [s], k_R, k_C [-]. Its numerator is k_C times the circuit's (module docstring): use
    two_body_transfer for the physics.
    """
    _check_positive(tau=tau, k_R=k_R, k_C=k_C)
    b1 = tau / (k_R * (1.0 + 1.0 / k_R) ** 2 * (1.0 + 1.0 / k_C))
    a1 = tau * (k_R * k_C + k_C + 1.0) / (k_C * k_R * (1.0 + 1.0 / k_R) * (1.0 + 1.0 / k_C))
    a2 = tau**2 / (k_R * k_C * (1.0 + 1.0 / k_R) ** 2 * (1.0 + 1.0 / k_C) ** 2)
    return (1.0, b1), (1.0, a1, a2)


def modal_form(tau: float, k_R: float, k_C: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """((tau1, tau2) [s], (w1, w2) [-]) with G(p) = sum w_i / (1 + tau_i p), tau1 > tau2 (eq 22 corrected).

    tau1 tau2 = a2 and tau1 + tau2 = a1 (the poles -1/tau_i); the residues w1 = (tau1 - b1)/(tau1 - tau2),
    w2 = (b1 - tau2)/(tau1 - tau2) are positive since the zero's b1 lies between tau2 and tau1.
    """
    (_, b1), (_, a1, a2) = two_body_transfer(tau, k_R, k_C)
    # larger root with the + sign (no cancellation), the smaller from the product
    tau1 = 0.5 * (a1 + math.sqrt(a1 * a1 - 4.0 * a2))
    tau2 = a2 / tau1
    w2 = (b1 - tau2) / (tau1 - tau2)
    return (tau1, tau2), (1.0 - w2, w2)


# ---- the model -----------------------------------------------------------------------------------


@dataclass(frozen=True)
class ThermalModel:
    """A normalised thermal filter, G(0) = 1, in modal form G(p) = sum w_i / (1 + tau_i p) (paper eq 21, 22).

    tau [s] the model's time constant (R_th C_th, or (R1 + R2)(C1 + C2)); k_R, k_C [-] the
    two-body ratios (None for one body); time_constants [s] the tau_i, largest first;
    weights [-] the w_i, positive, summing to 1. Build with one_body, two_body or two_body_rc.
    """

    tau: float
    time_constants: tuple[float, ...]
    weights: tuple[float, ...]
    k_R: float | None = None
    k_C: float | None = None

    def __post_init__(self) -> None:
        if len(self.time_constants) != len(self.weights) or not self.weights:
            raise ValueError("one weight per time constant, at least one")
        for t, w in zip(self.time_constants, self.weights, strict=True):
            _check_positive(time_constant=t, weight=w)
        # positive weights keep the step response monotone (equivalent_step relies on it)
        if abs(sum(self.weights) - 1.0) > 1e-12:
            raise ValueError(f"weights must sum to 1 (G(0) = 1), got {sum(self.weights)}")

    @property
    def bodies(self) -> int:
        """1 or 2: the number of thermal capacities."""
        return len(self.time_constants)


def one_body(tau: float) -> ThermalModel:
    """The one-body model G(p) = 1/(1 + tau p), tau = R_th C_th [s] (paper eq 21)."""
    _check_positive(tau=tau)
    return ThermalModel(tau=tau, time_constants=(tau,), weights=(1.0,))


def two_body(tau: float, k_R: float, k_C: float) -> ThermalModel:
    """The two-body model of fig 21 from tau = (R1 + R2)(C1 + C2) [s], k_R = R1/R2, k_C = C1/C2 [-] (eq 22)."""
    taus, weights = modal_form(tau, k_R, k_C)
    return ThermalModel(tau=tau, time_constants=taus, weights=weights, k_R=k_R, k_C=k_C)


def two_body_rc(R1: float, R2: float, C1: float, C2: float) -> ThermalModel:
    """The two-body model of fig 21 from R1, R2 [K/W] and C1, C2 [J/K] (paper eq 22)."""
    return two_body(*ratios_from_two_body(R1, R2, C1, C2))


def step_response(model: ThermalModel, t: np.ndarray) -> np.ndarray:
    """Unit-step response [-] of the normalised filter at times t [s] from rest: 1 - sum w_i exp(-t/tau_i).

    Zero for t <= 0. Written as -sum w_i expm1(-t/tau_i) to keep its digits at small t.
    """
    t = np.maximum(np.asarray(t, dtype=float), 0.0)
    out = np.zeros_like(t)
    for tau_i, w in zip(model.time_constants, model.weights, strict=True):
        out -= w * np.expm1(-t / tau_i)
    return out


# ---- exact first-order-hold recurrence -----------------------------------------------------------


def foh_gains(z: float) -> tuple[float, float, float]:
    """(a, g0, g1) [-] of the exact FOH step of tau s' = -s + u over dt, z = dt/tau [-].

    s(t + dt) = a s(t) + g0 u(t) + g1 u(t + dt) for u linear over the step: a = exp(-z),
    g0 = (1 - (1 + z) exp(-z))/z, g1 = (z - 1 + exp(-z))/z, g0 + g1 = 1 - a (constant u: the
    ZOH gain). Below z = 0.1 the Taylor series g0 = sum (-1)^(n+1) n z^n/(n+1)!,
    g1 = sum (-1)^(n+1) z^n/(n+1)!, n >= 1, replace the cancelling closed forms.
    """
    a = math.exp(-z)
    if z < _SERIES_BELOW:
        g0 = g1 = 0.0
        term = 1.0  # z^n / (n+1)! with its sign, n = 0 first
        for n in range(1, _SERIES_TERMS + 1):
            term *= -z / (n + 1)
            g0 -= n * term
            g1 -= term
        return a, g0, g1
    one_minus_a = -math.expm1(-z)
    return a, (one_minus_a - z * a) / z, (z - one_minus_a) / z


@lru_cache(maxsize=64)
def _block_matrix(z: float) -> tuple[np.ndarray, np.ndarray]:
    """(T, p): T[j, i] = a^(j-i) for j >= i else 0, p[j] = a^(j+1), a = exp(-z), j, i < _BLOCK."""
    # powers from exp(-z k) directly: products of a rounded a (relative error ~eps, i.e. eps/z on
    # the time constant, 1e-10 at dt/tau = 1e-6) would drift
    k = np.arange(_BLOCK)
    lag = k[:, None] - k[None, :]
    t = np.where(lag >= 0, np.exp(-z * np.maximum(lag, 0)), 0.0)
    # read-only: the cache hands out the same arrays to every caller
    t.flags.writeable = False
    p = np.exp(-z * (k + 1.0))
    p.flags.writeable = False
    return t, p


def _recurrence(z: float, e: np.ndarray, s0: float) -> np.ndarray:
    """s_k = a s_(k-1) + e_k for k = 0 .. n-1, s_(-1) = s0, a = exp(-z): all n values, vectorised.

    Blocks of _BLOCK samples: within a block, the response from a zero start is one matrix
    product; the block-end values obey the same recurrence with a^_BLOCK (solved recursively,
    _BLOCK times shorter), and each block then adds its carried start times a^(j+1).
    """
    n = e.size
    t, p = _block_matrix(z)
    if n <= _BLOCK:
        return t[:n, :n] @ e + s0 * p[:n]
    blocks = -(-n // _BLOCK)
    padded = np.zeros(blocks * _BLOCK)
    padded[:n] = e
    w = padded.reshape(blocks, _BLOCK) @ t.T
    ends = _recurrence(z * _BLOCK, w[:, -1].copy(), s0)
    starts = np.empty(blocks)
    starts[0] = s0
    starts[1:] = ends[:-1]
    w += starts[:, None] * p[None, :]
    return w.reshape(-1)[:n]


# ---- the filter over a mission profile -----------------------------------------------------------


@dataclass(frozen=True)
class FilterState:
    """The filter between two chunks of a record (paper 4.6).

    x [N^2] the modal outputs s_i (the filtered F^2 of each time constant; the output is
    sum w_i s_i); last_input [N^2] the last F^2 sample, None before the first; origin [s] the
    time of the first sample; samples [-] how many were filtered; dt [s] their step, None before
    the first; peak [N^2] the running maximum of the output (-inf before the first sample) and
    peak_time [s] the time of its first occurrence (nan before the first sample).
    """

    x: tuple[float, ...]
    last_input: float | None = None
    origin: float = 0.0
    samples: int = 0
    dt: float | None = None
    peak: float = -math.inf
    peak_time: float = math.nan


def initial_state(model: ThermalModel) -> FilterState:
    """The filter at rest: every modal output 0 [N^2], no sample yet."""
    return FilterState(x=(0.0,) * model.bodies)


@lru_cache(maxsize=64)
def _gains(time_constants: tuple[float, ...], dt: float) -> tuple[tuple[float, float, float, float, float], ...]:
    """Per mode (z, a, g0, g1, 1 - a) for the step dt [s] (foh_gains); cached for repeated chunk calls."""
    return tuple((dt / t, *foh_gains(dt / t), -math.expm1(-dt / t)) for t in time_constants)


def filter_square_load(
    model: ThermalModel,
    f_squared: np.ndarray,
    dt: float,
    state: FilterState,
    t0: float | None = None,
) -> tuple[np.ndarray, FilterState]:
    """F^2_filtered [N^2] at each sample of F^2 [N^2] sampled every dt [s], and the new state (paper eq 21, 22).

    The record is linear between samples (first-order hold, module docstring), including
    between the state's last sample and this chunk's first; the output at a sample is exact
    for that interpolant. From a state with no sample yet, the first sample is at t0 [s]
    (default 0) and its output is the state's own, sum w_i x_i (0 at rest): the record starts
    there. A continuing state fixes the time (origin + samples dt) and the step: t0, if given,
    and dt must match it, since a gap or a new rate would break the interpolation. Sample k of
    the whole record is at origin + k dt, so peak_time does not depend on the chunking.
    """
    u = np.asarray(f_squared, dtype=float)
    if u.ndim != 1:
        raise ValueError("f_squared must be one-dimensional")
    _check_positive(dt=dt)
    if state.samples == 0:
        origin = 0.0 if t0 is None else float(t0)
    else:
        origin = state.origin
        if state.dt is not None and abs(dt - state.dt) > 1e-12 * state.dt:
            raise ValueError(f"dt {dt} s differs from the record's {state.dt} s: resample, do not mix rates")
        expected = origin + state.samples * dt
        if t0 is not None and abs(t0 - expected) > 1e-9 * dt + 1e-12 * abs(expected):
            raise ValueError(f"t0 {t0} s is not the next sample of the record ({expected} s)")
    n = u.size
    if n == 0:
        return np.zeros(0), state
    if not np.isfinite(u).all():
        raise ValueError("f_squared must be finite")
    if len(state.x) != model.bodies:
        raise ValueError(f"state has {len(state.x)} modes, model {model.bodies}")

    gains = _gains(model.time_constants, float(dt))
    y = np.zeros(n)
    if state.last_input is None:
        # the first sample of a fresh record is its start: the output is the state's own
        y[0] = sum(w * s for w, s in zip(model.weights, state.x, strict=True))
        prev, rest, out = float(u[0]), u[1:], y[1:]
    else:
        prev, rest, out = state.last_input, u, y
    modes = list(state.x)
    if rest.size <= _LOOP_BELOW:
        values = rest.tolist()
        for m, ((_, _, g0, g1, c), w) in enumerate(zip(gains, model.weights, strict=True)):
            s, before = modes[m], prev
            for i, v in enumerate(values):
                # s + (drive - (1 - a) s): 1 - a from expm1 keeps the decay exact to rounding near a = 1
                s += g0 * before + g1 * v - c * s
                before = v
                out[i] += w * s
            modes[m] = s
    else:
        # segments of _SEGMENT samples keep every temporary in cache; the state crosses them exactly
        for i in range(0, rest.size, _SEGMENT):
            cur = rest[i : i + _SEGMENT]
            before = prev if i == 0 else float(rest[i - 1])
            for m, ((z, _, g0, g1, _), w) in enumerate(zip(gains, model.weights, strict=True)):
                drive = g1 * cur
                drive[0] += g0 * before
                drive[1:] += g0 * cur[:-1]
                s = _recurrence(z, drive, modes[m])
                out[i : i + _SEGMENT] += w * s
                modes[m] = float(s[-1])

    k = int(np.argmax(y))
    peak, peak_time = state.peak, state.peak_time
    if y[k] > peak:  # strict: the first occurrence keeps its time
        peak, peak_time = float(y[k]), origin + (state.samples + k) * dt
    new = FilterState(
        x=tuple(modes),
        last_input=float(u[-1]),
        origin=origin,
        samples=state.samples + n,
        dt=float(dt),
        peak=peak,
        peak_time=peak_time,
    )
    return y, new


def block_length(time_constants, step: float, largest: float = 1.0, tolerance: float = 1e-6) -> int:
    """Sampling intervals [-] per block of the block filter (filter_block_means) for ``tolerance``.

    A block of length h replaces the square load by its mean; for a load linear over the
    block the exact response then differs by (Delta F^2) z^2 / 12, z = h / tau, after the
    block (Notes of filter_block_means), so h <= tau_min sqrt(12 tolerance) keeps the
    error under ``tolerance`` times the change of F^2 within a block, for the fastest
    time constant tau_min [s] of the models filtered; h at most ``largest`` [s], at least
    one step [s].
    """
    _check_positive(step=step, largest=largest, tolerance=tolerance)
    h = min(largest, min(time_constants) * math.sqrt(12.0 * tolerance))
    return max(1, math.floor(h / step * (1.0 + 1e-12)))


def filter_block_means(
    model: ThermalModel, means: np.ndarray, block: float, state: FilterState, last: float | None = None
) -> tuple[np.ndarray, FilterState]:
    """F^2_filtered [N^2] at the end of each block of a load given as block means [N^2] (paper eq 21, 22).

    Every block lasts ``block`` [s], the last one ``last`` [s] if given (a record's partial
    last block). The load is held at each block's mean over the block (zero-order hold of
    the mean), for which the recurrence s <- a s + (1 - a) u, a = exp(-h / tau), per mode
    is exact: a constant load, a rest (one zero block of any length) and a step at a block
    edge are filtered without error. The state's ``origin`` is the time at its end [s]
    (blocks of any length follow each other); its peak and peak time are those of the block
    ends.

    Notes: for a load linear over a block, u = u_mean + g (t - t_mid), the exact change of
    a mode over the block is its hold response plus g h z^2 / 12 + O(z^3) with z = h / tau
    (expand the convolution integral of (t - t_mid) e^{-(h - t)/tau} / tau in z): the error
    is second order in h / tau, and it does not accumulate (each mode decays it).
    """
    u = np.asarray(means, dtype=float)
    if u.ndim != 1:
        raise ValueError("means must be one-dimensional")
    _check_positive(block=block)
    if last is not None:
        _check_positive(last=last)
    if len(state.x) != model.bodies:
        raise ValueError(f"state has {len(state.x)} modes, model {model.bodies}")
    n = u.size
    if n == 0:
        return np.zeros(0), state
    if not np.isfinite(u).all():
        raise ValueError("means must be finite")
    whole = n - 1 if last is not None else n
    y = np.zeros(n)
    modes = list(state.x)
    for m, (tau_i, w) in enumerate(zip(model.time_constants, model.weights, strict=True)):
        s = modes[m]
        if whole:
            z = block / tau_i
            path = _recurrence(z, -math.expm1(-z) * u[:whole], s)
            y[:whole] += w * path
            s = float(path[-1])
        if last is not None:
            c = -math.expm1(-last / tau_i)
            s += c * (float(u[-1]) - s)
            y[-1] += w * s
        modes[m] = s
    ends = state.origin + block * np.arange(1, n + 1)
    if last is not None:
        ends[-1] = state.origin + block * whole + last
    k = int(np.argmax(y))
    peak, peak_time = state.peak, state.peak_time
    if y[k] > peak:  # strict: the first occurrence keeps its time
        peak, peak_time = float(y[k]), float(ends[k])
    new = FilterState(
        x=tuple(modes),
        last_input=float(u[-1]),
        origin=float(ends[-1]),
        samples=state.samples + n,
        dt=float(block),
        peak=peak,
        peak_time=peak_time,
    )
    return y, new


#: blocks filtered at a time by filter_block_means_segments: a record's temporaries stay
#: at a few segments (8 MB each) instead of growing with its length
SEGMENT = 1 << 20


def filter_block_means_segments(
    model: ThermalModel,
    means: np.ndarray,
    block: float,
    state: FilterState,
    last: float | None = None,
    segment: int = SEGMENT,
) -> Iterator[tuple[np.ndarray, FilterState]]:
    """filter_block_means over ``segment`` blocks at a time, the state carried from one to the
    next: yields each segment's F^2_filtered [N^2] at its block ends and the state after it
    (the last one's is the record's, peak included).

    The same recurrence, split at the segment ends: equal to the whole call to rounding
    (the carried start enters each segment as it enters the whole call's next block).
    """
    n = len(means)  # an array, or any series read by slices (emaspec.reduction.blocks.BlockSeries)
    if n == 0:
        yield np.zeros(0), state
        return
    for lo in range(0, n, segment):
        hi = min(lo + segment, n)
        y, state = filter_block_means(model, means[lo:hi], block, state, last if hi == n else None)
        yield y, state


def block_means_states(
    models: list[ThermalModel], means: np.ndarray, block: float, states: list[FilterState], last: float | None = None
) -> list[FilterState]:
    """filter_block_means for several models over one series, keeping each one's state and peak only.

    One compiled pass over the blocks for every mode of every model
    (emaspec.physics.thermal_kernel), instead of a vectorised recurrence and an output series
    a mode: the thermal envelope's 31 models over a long record. The states are those
    filter_block_means gives (to rounding: the same recurrence, summed in order).
    """
    from emaspec.physics.thermal_kernel import modal_peaks

    n = len(means)  # an array, or any series read by slices (emaspec.reduction.blocks.BlockSeries)
    if n == 0:
        return list(states)
    _check_positive(block=block)
    if last is not None:
        _check_positive(last=last)
    taus = [t for m in models for t in m.time_constants]
    owner = np.array([i for i, m in enumerate(models) for _ in m.time_constants], dtype=np.int64)
    a = np.array([math.exp(-block / t) for t in taus])
    g = np.array([-math.expm1(-block / t) for t in taus])
    c = np.array([-math.expm1(-last / t) for t in taus]) if last is not None else np.zeros(len(taus))
    w = np.array([x for m in models for x in m.weights])
    s = np.array([x for st in states for x in st.x], dtype=float)
    peak = np.array([st.peak for st in states], dtype=float)
    index = np.full(len(models), -1, dtype=np.int64)
    whole = n - 1 if last is not None else n
    for lo in range(0, n, SEGMENT):  # the states carried from segment to segment: the same recurrence
        u = np.ascontiguousarray(means[lo : min(lo + SEGMENT, n)], dtype=float)
        if not np.isfinite(u).all():
            raise ValueError("means must be finite")
        modal_peaks(u, a, g, c, w, s, owner, len(models), whole - lo, lo, peak, index)
    out, at = [], 0
    for i, (m, st) in enumerate(zip(models, states, strict=True)):
        x = tuple(float(v) for v in s[at : at + m.bodies])
        at += m.bodies
        end = st.origin + block * whole + last if last is not None else st.origin + block * n
        k = int(index[i])
        if k < 0:
            found, when = st.peak, st.peak_time
        else:
            when = st.origin + block * (k + 1) if k < whole else end
            found = float(peak[i])
        out.append(
            FilterState(
                x=x,
                last_input=float(u[-1]),
                origin=float(end),
                samples=st.samples + n,
                dt=float(block),
                peak=found,
                peak_time=float(when),
            )
        )
    return out


# ---- what the filter's peak means (paper eq 20, 4.5, 4.6.2) -------------------------------------


def filtered_rms(peak_f_squared: float) -> float:
    """The RMS load F_rms [N] = sqrt(max_t F^2_filtered) from the peak filtered square load [N^2] (paper 4.5).

    Notes: eq 20 as converted writes F_RMS = sqrt((1/T) int F_filtered^2 dt), a time mean; the
    sizing of 4.5 uses "the maximum filtered square load", the worst overheat, which is this.
    """
    if not peak_f_squared >= 0.0:
        raise ValueError(f"a peak filtered square load is >= 0 [N^2], got {peak_f_squared}")
    return math.sqrt(peak_f_squared)


def plain_rms(f: np.ndarray) -> float:
    """The unfiltered RMS sqrt(mean F^2) [N] of load samples f [N] (paper eq 20 without the filter).

    Equally spaced samples; the mean of the record, not the worst window the filter sees.
    """
    f = np.asarray(f, dtype=float)
    if f.size == 0:
        raise ValueError("no load samples")
    return math.sqrt(float(np.mean(f * f)))


def equivalent_step(model: ThermalModel, peak_f_squared: float, duration: float) -> float:
    """The constant load F_eq [N] that, from rest for duration [s], reaches peak_f_squared [N^2] (paper 4.6.2).

    The filter is linear and its unit-step response s(t) rises monotonically (positive modal
    weights, module docstring), and after the load is removed the output falls (the impulse
    response decreases), so the peak of a step of F_eq^2 held for D is F_eq^2 s(D), at t = D:
    F_eq = sqrt(peak / s(D)), closed form for one and two bodies alike.
    """
    _check_positive(duration=duration)
    if not peak_f_squared >= 0.0:
        raise ValueError(f"a peak filtered square load is >= 0 [N^2], got {peak_f_squared}")
    rise = float(step_response(model, np.asarray([duration]))[0])
    return math.sqrt(peak_f_squared / rise)
