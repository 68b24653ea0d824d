"""The hinge load model (paper section 4.2): the hinge moment of a control surface.

    T = q (k_c + k_alpha alpha + k_beta beta)                              (paper eq 12)

with q the dynamic pressure [Pa], alpha the wing angle of attack [rad], beta the surface
deflection [rad] and T the hinge moment [N*m]. The k_i fold the surface's reference area
and chord into the classical hinge-moment coefficients, hence k_c [N*m/Pa] and k_alpha,
k_beta [N*m/(Pa*rad)]. They change with the air flow: per flight phase (slats and flaps
change them at take-off and landing, paper 4.2.2) and, for k_beta, with q itself (fig 12).

Fitting is ordinary least squares (numpy.linalg) per flight phase, with the rank of the
design matrix checked first so that a record which cannot separate two coefficients
gives a clear LoadFitError rather than arbitrary numbers. Pure functions, SI units, no I/O.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# Rank test: a singular value below RANK_RTOL times the largest, after scaling every
# design-matrix column to unit norm, counts as zero. Flight records are often stored in
# single precision (relative rounding ~6e-8) or as 6-digit text; two columns equal up to
# that rounding are collinear for every practical purpose, and a fit through them would
# amplify the data's relative error by more than 1/RANK_RTOL = 1e6.
RANK_RTOL = 1e-6

# A coefficient is undetermined when a null vector of the scaled design matrix (a unit
# vector) has a component larger than this on it; rounding leaves ~1e-16 on the others.
_SUPPORT_TOL = 1e-6

# Three coefficients and at least one residual degree of freedom: with 3 samples any
# full-rank phase is fitted exactly and rms_error = 0 would say nothing about the model.
MIN_PHASE_SAMPLES = 4

_COEFFICIENTS = ("k_c", "k_alpha", "k_beta")


class LoadFitError(ValueError):
    """Data that cannot give a load model (paper 4.2); the message says what and where."""


# ---- the model (paper eq 12, fig 12) -----------------------------------------------------------


def hinge_moment(q, alpha, beta, k_c, k_alpha, k_beta):
    """Hinge moment T [N*m] = q (k_c + k_alpha alpha + k_beta beta) (paper eq 12).

    q dynamic pressure [Pa], alpha wing angle of attack [rad], beta surface deflection
    [rad], k_c [N*m/Pa], k_alpha and k_beta [N*m/(Pa*rad)]. Scalars or numpy arrays,
    broadcast together: k_beta may be an array the shape of q, for k_beta = f(q) (fig 12).
    """
    return q * (k_c + k_alpha * alpha + k_beta * beta)


def kbeta_from_table(q, q_table, kbeta_table):
    """k_beta [N*m/(Pa*rad)] at q [Pa], linear in a table k_beta = f(q) (paper fig 12).

    q_table [Pa] strictly increasing, kbeta_table [N*m/(Pa*rad)] one value per entry.
    Outside the table's range k_beta is held at the first or last entry (no
    extrapolation: a straight line through the end points can change k_beta's sign, a
    held end value cannot). Raises LoadFitError for a malformed table.
    """
    qt = _vector("q_table", q_table)
    kt = _vector("kbeta_table", kbeta_table)
    if qt.size != kt.size:
        raise LoadFitError(f"q_table and kbeta_table must have one value per entry (got {qt.size} and {kt.size})")
    if qt.size == 0:
        raise LoadFitError("the k_beta table is empty")
    _check_finite({"q_table": qt, "kbeta_table": kt})
    steps = np.diff(qt)
    if np.any(steps <= 0.0):
        i = int(np.flatnonzero(steps <= 0.0)[0]) + 1
        raise LoadFitError(
            f"q_table must be strictly increasing: q_table[{i}] = {qt[i]:.6g} Pa"
            f" does not exceed q_table[{i - 1}] = {qt[i - 1]:.6g} Pa"
        )
    # np.interp holds the end values outside [q_table[0], q_table[-1]]
    return np.interp(q, qt, kt)


def kbeta_polynomial(q, coefficients):
    """k_beta [N*m/(Pa*rad)] = sum_i c_i q^i at q [Pa], a polynomial k_beta = f(q) (paper fig 12).

    coefficients c_0, c_1, ... lowest power first, c_i [N*m/(Pa^(i+1)*rad)].
    """
    return np.polynomial.polynomial.polyval(q, np.asarray(coefficients, dtype=float))


def fit_kbeta_polynomial(q, kbeta, degree: int) -> np.ndarray:
    """Least-squares coefficients c_0 .. c_degree of k_beta = sum_i c_i q^i (paper fig 12).

    q [Pa], kbeta [N*m/(Pa*rad)], e.g. the output of kbeta_by_q. Returns the coefficients
    lowest power first, c_i [N*m/(Pa^(i+1)*rad)], for kbeta_polynomial. Raises
    LoadFitError when fewer than degree + 1 distinct q values are given (the polynomial
    is then not determined).
    """
    if isinstance(degree, bool) or not isinstance(degree, int | np.integer) or degree < 0:
        raise LoadFitError(f"the polynomial degree must be a whole number >= 0 (got {degree!r})")
    arrays = _samples(q=q, kbeta=kbeta)
    qv, kv = arrays["q"], arrays["kbeta"]
    distinct = np.unique(qv).size
    if distinct < degree + 1:
        raise LoadFitError(
            f"a degree-{degree} polynomial for k_beta(q) needs at least {degree + 1} distinct q values (got {distinct})"
        )
    # polyfit scales the Vandermonde columns before solving, so q in Pa (q^i up to ~1e12
    # for a cubic) does not spoil the conditioning
    return np.polynomial.polynomial.polyfit(qv, kv, degree)


# ---- fitting per flight phase ------------------------------------------------------------------


@dataclass(frozen=True)
class PhaseFit:
    """Eq 12 coefficients fitted on one flight phase, and how well they fit.

    k_c [N*m/Pa], k_alpha and k_beta [N*m/(Pa*rad)]; samples [-] how many were fitted;
    rms_error and max_abs_error [N*m] of the residual T - T_model; r_squared [-] the
    coefficient of determination 1 - SS_res/SS_tot about the phase's mean moment (nan
    when the recorded moment is constant in the phase).
    """

    name: str
    k_c: float
    k_alpha: float
    k_beta: float
    samples: int
    rms_error: float
    r_squared: float
    max_abs_error: float


@dataclass(frozen=True)
class LoadFit:
    """Eq 12 fitted per flight phase (paper 4.2.2), phases sorted by name.

    rms_error [N*m] and r_squared [-] over all samples pooled, each modelled with its own
    phase's coefficients; worst_phase the name of the phase with the largest rms_error.
    """

    phases: tuple[PhaseFit, ...]
    rms_error: float
    r_squared: float
    worst_phase: str

    def phase(self, name: str) -> PhaseFit:
        """The fit of the phase called ``name``; LoadFitError if there is none."""
        for p in self.phases:
            if p.name == name:
                return p
        known = ", ".join(repr(p.name) for p in self.phases)
        raise LoadFitError(f"phase {name!r} is not in the load fit (fitted phases: {known})")


def fit_hinge_load(q, alpha, beta, moment, phase) -> LoadFit:
    """Fit (k_c, k_alpha, k_beta) of eq 12 per flight phase by least squares (paper eq 12, 4.2.2).

    q [Pa], alpha [rad], beta [rad], moment [N*m]: one value a sample; phase: one str
    label a sample (or one str for all). In each phase, T = [q, q alpha, q beta] (k_c,
    k_alpha, k_beta). Raises LoadFitError, naming the array or the phase, when the arrays
    differ in length or hold NaN/inf, a phase has fewer than 4 samples, or a phase's
    record cannot separate the coefficients (e.g. alpha and beta collinear, or alpha
    constant, which confounds k_c with k_alpha whatever q does).
    """
    arrays, labels = _phase_samples(q, alpha, beta, moment, phase)
    qv, av, bv, tv = arrays["q"], arrays["alpha"], arrays["beta"], arrays["moment"]
    fits = []
    residual = np.empty_like(tv)
    for name in sorted(set(labels.tolist())):
        idx = np.flatnonzero(labels == name)
        if idx.size < MIN_PHASE_SAMPLES:
            raise LoadFitError(
                f"phase {name!r} has {idx.size} sample{'s' if idx.size != 1 else ''}; fitting k_c, k_alpha"
                f" and k_beta needs at least {MIN_PHASE_SAMPLES} (3 coefficients and one residual)"
            )
        qp, ap, bp, tp = qv[idx], av[idx], bv[idx], tv[idx]
        design = np.column_stack([qp, qp * ap, qp * bp])
        coef, s, vt, norms = _lstsq(design, tp)
        if s[-1] <= RANK_RTOL * s[0]:
            raise LoadFitError(_rank_message(name, qp, ap, bp, s, vt, norms))
        r = tp - design @ coef
        residual[idx] = r
        fits.append(
            PhaseFit(
                name=name,
                k_c=float(coef[0]),
                k_alpha=float(coef[1]),
                k_beta=float(coef[2]),
                samples=int(idx.size),
                rms_error=_rms(r),
                r_squared=_r_squared(r, tp),
                max_abs_error=float(np.max(np.abs(r))),
            )
        )
    worst = max(fits, key=lambda f: f.rms_error)  # max keeps the first (by name) on a tie
    return LoadFit(
        phases=tuple(fits),
        rms_error=_rms(residual),
        r_squared=_r_squared(residual, tv),
        worst_phase=worst.name,
    )


def kbeta_by_q(q, alpha, beta, moment, bins: int) -> tuple[np.ndarray, np.ndarray]:
    """k_beta against q: eq 12 fitted in equal-count bins of q (paper fig 12).

    q [Pa] > 0, alpha [rad], beta [rad], moment [N*m], one value a sample, of one
    aerodynamic configuration (k_c and k_alpha are fitted per bin, but slats and flaps
    change k_beta too). The samples are sorted by q and split into ``bins`` bins of equal
    count (sizes differ by at most one); in each, T/q = k_c + k_alpha alpha + k_beta beta
    is fitted by least squares. Returns (q_center [Pa], the mean q of each bin; k_beta
    [N*m/(Pa*rad)]), ascending in q.

    A bin whose record does not determine k_beta (beta constant, or a linear function of
    alpha) is left out. A bin at one alpha, as in the paper's study ("same alpha angle"),
    cannot separate k_c from k_alpha but does determine k_beta, and is kept. Raises
    LoadFitError when no bin is left, or when the bins would hold fewer than 4 samples.
    """
    arrays = _samples(q=q, alpha=alpha, beta=beta, moment=moment)
    qv, av, bv, tv = arrays["q"], arrays["alpha"], arrays["beta"], arrays["moment"]
    if isinstance(bins, bool) or not isinstance(bins, int | np.integer) or bins < 1:
        raise LoadFitError(f"the number of q bins must be a whole number >= 1 (got {bins!r})")
    if np.any(qv <= 0.0):
        i = int(np.flatnonzero(qv <= 0.0)[0])
        raise LoadFitError(f"q must be positive to fit T/q: q[{i}] = {qv[i]:.6g} Pa")
    if qv.size // bins < MIN_PHASE_SAMPLES:
        raise LoadFitError(
            f"{qv.size} samples in {bins} bins leaves {qv.size // bins} a bin; each bin needs at least"
            f" {MIN_PHASE_SAMPLES} (3 coefficients and one residual): use at most {qv.size // MIN_PHASE_SAMPLES} bins"
        )
    order = np.argsort(qv, kind="stable")  # stable: ties in q keep the record's order, reproducibly
    centers, kbetas = [], []
    for idx in np.array_split(order, bins):
        ap, bp = av[idx], bv[idx]
        design = np.column_stack([np.ones_like(ap), ap, bp])
        coef, s, vt, _ = _lstsq(design, tv[idx] / qv[idx])
        null = vt[s <= RANK_RTOL * s[0]]
        if np.any(np.abs(null[:, 2]) > _SUPPORT_TOL):
            continue  # k_beta not determined here; the truncated solution's k_beta is arbitrary
        centers.append(float(np.mean(qv[idx])))
        kbetas.append(float(coef[2]))
    if not centers:
        raise LoadFitError(
            f"no q bin determines k_beta: in each of the {bins} bins beta is constant or a linear function of alpha"
        )
    return np.array(centers), np.array(kbetas)


# ---- model against record (paper fig 13) -------------------------------------------------------


@dataclass(frozen=True, eq=False)
class PhaseComparison:
    """Recorded and modelled hinge moment of one phase (paper fig 13), read-only arrays.

    index [-] positions of the kept samples in the input arrays; recorded and model [N*m]
    the moments there. eq=False: arrays have no single truth value to compare.
    """

    phase: str
    index: np.ndarray
    recorded: np.ndarray
    model: np.ndarray


def model_vs_record(q, alpha, beta, moment, phase, fit: LoadFit, max_points: int = 2000) -> tuple[PhaseComparison, ...]:
    """Per phase, the recorded moment and eq 12 with that phase's fitted coefficients (paper fig 13).

    q [Pa], alpha [rad], beta [rad], moment [N*m], phase labels as for fit_hinge_load;
    fit from fit_hinge_load. Each phase's samples are decimated by a stride
    ceil(n / max_points) so that no series exceeds max_points (a plot of 1e6 points shows
    no more than one of 2000). Phases sorted by name; LoadFitError for a phase not in fit.
    """
    if isinstance(max_points, bool) or not isinstance(max_points, int | np.integer) or max_points < 1:
        raise LoadFitError(f"max_points must be a whole number >= 1 (got {max_points!r})")
    arrays, labels = _phase_samples(q, alpha, beta, moment, phase)
    out = []
    for name in sorted(set(labels.tolist())):
        p = fit.phase(name)
        idx = np.flatnonzero(labels == name)
        stride = math.ceil(idx.size / max_points)
        kept = idx[::stride]
        model = hinge_moment(arrays["q"][kept], arrays["alpha"][kept], arrays["beta"][kept], p.k_c, p.k_alpha, p.k_beta)
        recorded = arrays["moment"][kept]
        for a in (kept, recorded, model):
            a.setflags(write=False)  # the dataclass is frozen; so are its arrays
        out.append(PhaseComparison(phase=name, index=kept, recorded=recorded, model=model))
    return tuple(out)


# ---- helpers -----------------------------------------------------------------------------------


def _vector(name: str, x) -> np.ndarray:
    """x as a 1-D float array, or LoadFitError naming it."""
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise LoadFitError(f"{name} must be numbers") from None
    if a.ndim != 1:
        raise LoadFitError(f"{name} must be a 1-D array of samples (got shape {a.shape})")
    return a


def _check_finite(arrays: dict[str, np.ndarray]) -> None:
    """LoadFitError naming the first array with a NaN or inf, and the first bad index in it."""
    for name, a in arrays.items():
        bad = np.flatnonzero(~np.isfinite(a))
        if bad.size:
            i = int(bad[0])
            more = f" ({bad.size} non-finite values in all)" if bad.size > 1 else ""
            raise LoadFitError(f"{name}[{i}] is {a[i]}: every sample must be a finite number{more}")


def _samples(**named) -> dict[str, np.ndarray]:
    """The named arrays as 1-D float arrays of one length, all finite, at least one sample."""
    arrays = {name: _vector(name, x) for name, x in named.items()}
    lengths = {name: a.size for name, a in arrays.items()}
    if len(set(lengths.values())) > 1:
        got = ", ".join(f"{name} {n}" for name, n in lengths.items())
        raise LoadFitError(f"{_join(list(arrays))} must have one value per sample (got lengths {got})")
    if not next(iter(lengths.values())):
        raise LoadFitError("no samples given")
    _check_finite(arrays)
    return arrays


def _phase_samples(q, alpha, beta, moment, phase) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """Validated sample arrays and the phase labels as a str array of the same length."""
    n = np.size(q)
    if isinstance(phase, str):
        phase = [phase] * n  # one label for the whole record
    labels = np.asarray(phase, dtype=object)
    if labels.ndim != 1:
        raise LoadFitError(f"phase must be a 1-D array of labels (got shape {labels.shape})")
    arrays = _samples(q=q, alpha=alpha, beta=beta, moment=moment)
    if labels.size != arrays["q"].size:
        got = ", ".join(f"{name} {a.size}" for name, a in arrays.items())
        raise LoadFitError(
            f"q, alpha, beta, moment and phase must have one value per sample (got lengths {got}, phase {labels.size})"
        )
    not_str = [i for i, x in enumerate(labels) if not isinstance(x, str)]
    if not_str:
        i = not_str[0]
        raise LoadFitError(f"phase[{i}] is {labels[i]!r}: every phase label must be a string")
    return arrays, labels.astype(str)


def _join(names: list[str]) -> str:
    return ", ".join(names[:-1]) + " and " + names[-1] if len(names) > 1 else names[0]


def _lstsq(design: np.ndarray, y: np.ndarray):
    """Least squares on unit-norm columns: (coefficients, singular values, V^T, column norms).

    Scaling makes the rank test independent of units (q in Pa against alpha in rad); the
    singular values are descending. Directions below RANK_RTOL are truncated (minimum norm).
    """
    norms = np.linalg.norm(design, axis=0)
    norms = np.where(norms > 0.0, norms, 1.0)  # a zero column stays zero: a zero singular value
    scaled = design / norms
    _, s, vt = np.linalg.svd(scaled, full_matrices=False)
    sol = np.linalg.lstsq(scaled, y, rcond=RANK_RTOL)[0]
    return sol / norms, s, vt, norms


def _rms(r: np.ndarray) -> float:
    return float(np.sqrt(np.mean(r * r)))


def _r_squared(residual: np.ndarray, y: np.ndarray) -> float:
    ss_tot = float(np.sum((y - np.mean(y)) ** 2))
    if ss_tot == 0.0:
        return math.nan  # a constant moment: there is no variance to explain
    return 1.0 - float(np.sum(residual * residual)) / ss_tot


def _rank_message(name: str, q, alpha, beta, s, vt, norms) -> str:
    """Why phase ``name``'s design [q, q alpha, q beta] is rank-deficient, for the user."""
    where = f"in phase {name!r}"
    if not np.any(q != 0.0):
        return (
            f"q is zero in every sample of phase {name!r}: the moment carries no information on k_c, k_alpha or k_beta"
        )
    null = vt[s <= RANK_RTOL * s[0]]
    support = tuple(np.any(np.abs(null) > _SUPPORT_TOL, axis=0))
    undetermined = [c for c, u in zip(_COEFFICIENTS, support, strict=True) if u]
    which = _join(undetermined)
    if len(null) == 1:
        # the null vector u in physical units: u_c + u_alpha alpha + u_beta beta = 0 where q != 0
        u_c, u_a, u_b = null[0] / norms
        if support == (False, True, True):
            return (
                f"α and β are collinear {where} (β ≈ {-u_a / u_b:.4g}·α): k_alpha and k_beta cannot be separated;"
                " the record needs surface deflections that do not follow the angle of attack"
            )
        if support == (True, True, False):
            return (
                f"α is constant {where} (α ≈ {-u_c / u_a:.4g} rad): k_c and k_alpha cannot be separated,"
                " whatever q does; the record needs several angles of attack"
            )
        if support == (True, False, True):
            return (
                f"β is constant {where} (β ≈ {-u_c / u_b:.4g} rad): k_c and k_beta cannot be separated;"
                " the record needs several surface deflections"
            )
        if support == (False, True, False):
            return f"α is zero in every sample of phase {name!r}: k_alpha cannot be determined"
        if support == (False, False, True):
            return f"β is zero in every sample of phase {name!r}: k_beta cannot be determined"
        if support == (True, True, True):
            return (
                f"β is a linear function of α {where} (β ≈ {-u_c / u_b:.4g} + {-u_a / u_b:.4g}·α):"
                " k_c, k_alpha and k_beta cannot be separated"
            )
    hints = []
    for sym, x in (("α", alpha), ("β", beta)):
        if np.ptp(x) <= RANK_RTOL * max(float(np.max(np.abs(x))), 1e-300):
            hints.append(f"{sym} is constant ({float(x[0]):.4g} rad)")
    hint = f" ({'; '.join(hints)})" if hints else ""
    return (
        f"the columns q, q·α, q·β are linearly dependent {where}{hint}: {which} cannot be determined;"
        " the record needs angles of attack and surface deflections that vary independently"
    )


@dataclass
class NormalEquations:
    """Mergeable least-squares sums of eq 12 over one phase's samples, for records read chunk by chunk.

    With the design X = [q, q alpha, q beta] and the moment y: n, X^T X, X^T y, and the range
    of alpha and beta (for the rank message). Sums add across chunks in any order, so a
    fit from them does not depend on how the record was split (up to rounding). ``solve``
    gives (k_c, k_alpha, k_beta) as fit_hinge_load does on the whole phase: columns scaled
    to unit norm, the rank tested at RANK_RTOL on the singular values (the square roots of
    the scaled X^T X's eigenvalues; its smallest is resolved to ~eps of the largest, far
    below the RANK_RTOL^2 = 1e-12 the test needs).
    """

    n: int = 0
    xtx: np.ndarray = None
    xty: np.ndarray = None
    ranges: np.ndarray = None  # [[alpha_min, beta_min], [alpha_max, beta_max]]

    def __post_init__(self) -> None:
        self.xtx = np.zeros((3, 3)) if self.xtx is None else self.xtx
        self.xty = np.zeros(3) if self.xty is None else self.xty
        self.ranges = np.array([[np.inf, np.inf], [-np.inf, -np.inf]]) if self.ranges is None else self.ranges

    def add(self, q, alpha, beta, moment) -> None:
        """Add samples q [Pa], alpha [rad], beta [rad], moment [N*m] (equal lengths)."""
        q, alpha, beta, y = (np.asarray(x, dtype=float) for x in (q, alpha, beta, moment))
        if q.size == 0:
            return
        design = np.column_stack([q, q * alpha, q * beta])
        self.n += q.size
        self.xtx += design.T @ design
        self.xty += design.T @ y
        self.ranges[0] = np.minimum(self.ranges[0], (alpha.min(), beta.min()))
        self.ranges[1] = np.maximum(self.ranges[1], (alpha.max(), beta.max()))

    def merge(self, other: NormalEquations) -> NormalEquations:
        ranges = np.array([np.minimum(self.ranges[0], other.ranges[0]), np.maximum(self.ranges[1], other.ranges[1])])
        return NormalEquations(self.n + other.n, self.xtx + other.xtx, self.xty + other.xty, ranges)

    def solve(self, name: str) -> tuple[float, float, float]:
        """(k_c, k_alpha, k_beta) of phase ``name``; LoadFitError when the sums cannot separate them."""
        if self.n < MIN_PHASE_SAMPLES:
            raise LoadFitError(
                f"phase {name!r} has {self.n} sample{'s' if self.n != 1 else ''}; fitting k_c, k_alpha"
                f" and k_beta needs at least {MIN_PHASE_SAMPLES} (3 coefficients and one residual)"
            )
        norms = np.sqrt(np.diag(self.xtx))
        norms = np.where(norms > 0.0, norms, 1.0)
        scaled = self.xtx / np.outer(norms, norms)
        eig, vec = np.linalg.eigh(scaled)  # ascending
        s = np.sqrt(np.clip(eig[::-1], 0.0, None))
        vt = vec[:, ::-1].T
        if s[-1] <= RANK_RTOL * s[0]:
            q_any = np.array([1.0 if self.xtx[0, 0] > 0 else 0.0])
            raise LoadFitError(_rank_message(name, q_any, self.ranges[:, 0], self.ranges[:, 1], s, vt, norms))
        coef = np.linalg.solve(scaled, self.xty / norms) / norms
        return float(coef[0]), float(coef[1]), float(coef[2])
