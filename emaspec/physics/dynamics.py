"""The actuator's dynamic model: a second-order closed loop (paper section 4.1).

    G(s) = wn^2 / (s^2 + 2 xi wn s + wn^2)

with wn the natural frequency [rad/s] and xi the damping ratio [-]. Pure functions,
SI units, no I/O. Each function names the equation it implements; where the paper's
converted text gives only a constant (eq 5, eq 7 at xi = 0.7) the exact form is used and
the paper's constant is a test.

Notation: r = omega / wn is the normalised frequency [-]; tau = t * wn normalised time [-].
"""

from __future__ import annotations

import math
from functools import lru_cache

SETTLING_BAND = 0.05  # the 95 % - 105 % band of the response time (paper 4.1.1)


# ---- frequency response --------------------------------------------------------------------


def gain(omega: float, wn: float, xi: float) -> float:
    """|G(j omega)| [-] of the second-order model (paper fig 9).

    |G| = 1 / sqrt((1 - r^2)^2 + (2 xi r)^2), r = omega/wn. omega, wn [rad/s]; xi [-].
    """
    r = omega / wn
    return 1.0 / math.sqrt((1.0 - r * r) ** 2 + (2.0 * xi * r) ** 2)


def phase(omega: float, wn: float, xi: float) -> float:
    """arg G(j omega) [rad], in (-pi, 0]: the output lags (paper fig 9).

    phi = -atan2(2 xi r, 1 - r^2), r = omega/wn. omega, wn [rad/s]; xi [-].
    """
    r = omega / wn
    return -math.atan2(2.0 * xi * r, 1.0 - r * r)


def ratio_at_phase(phi: float, xi: float) -> float:
    """The normalised frequency r = omega/wn [-] where the phase equals phi [rad], -pi < phi < 0.

    Notes: from tan(-phi) = 2 xi r / (1 - r^2): r^2 + 2 xi cot(-phi) r - 1 = 0, whose
    positive root r = -xi cot(-phi) + sqrt(xi^2 cot^2(-phi) + 1) holds on both sides of
    r = 1 (the phase is monotone in r, so this r is unique).
    """
    if not -math.pi < phi < 0.0:
        raise ValueError(f"phase {phi} rad is outside (-pi, 0)")
    c = xi / math.tan(-phi)
    return -c + math.sqrt(c * c + 1.0)


def ratios_above_gain(g: float, xi: float) -> tuple[float, float] | None:
    """The open interval (r_lo, r_hi) [-] of normalised frequency where |G| > g, or None.

    Notes: with u = r^2 and a = 1 - 2 xi^2, |G|^-2 = (u - a)^2 + 1 - a^2, so |G| > g
    where (u - a)^2 < D = 1/g^2 - 1 + a^2. r_lo is 0 when |G(0)| = 1 > g.
    """
    a = 1.0 - 2.0 * xi * xi
    d = 1.0 / (g * g) - 1.0 + a * a
    if d <= 0.0:
        return None
    u_hi = a + math.sqrt(d)
    if u_hi <= 0.0:
        return None
    u_lo = max(0.0, a - math.sqrt(d))
    return math.sqrt(u_lo), math.sqrt(u_hi)


def resonance_peak(xi: float) -> float:
    """Peak of |G| [-]: 1/(2 xi sqrt(1 - xi^2)) for xi < 1/sqrt(2), else 1 (at omega = 0)."""
    if xi >= math.sqrt(0.5):
        return 1.0
    return 1.0 / (2.0 * xi * math.sqrt(1.0 - xi * xi))


# ---- step response -------------------------------------------------------------------------


def step_response(tau: float, xi: float) -> float:
    """Unit-step response y [-] at normalised time tau = t*wn [-], any xi > 0.

    Underdamped: y = 1 - exp(-xi tau) sin(sqrt(1-xi^2) tau + acos xi) / sqrt(1-xi^2);
    critically damped: y = 1 - (1 + tau) exp(-tau); overdamped, with poles
    s1,2 = -xi -+ sqrt(xi^2 - 1): y = 1 - (s2 exp(s1 tau) - s1 exp(s2 tau)) / (s2 - s1).
    """
    if tau <= 0.0:
        return 0.0
    if xi < 1.0:
        w = math.sqrt(1.0 - xi * xi)
        return 1.0 - math.exp(-xi * tau) * math.sin(w * tau + math.acos(xi)) / w
    if xi == 1.0:
        return 1.0 - (1.0 + tau) * math.exp(-tau)
    q = math.sqrt(xi * xi - 1.0)
    s1, s2 = -xi + q, -xi - q
    return 1.0 - (s2 * math.exp(s1 * tau) - s1 * math.exp(s2 * tau)) / (s2 - s1)


def overshoot(xi: float) -> float:
    """Step overshoot [-] as a share of the step: exp(-pi xi / sqrt(1 - xi^2)), 0 for xi >= 1."""
    if xi >= 1.0:
        return 0.0
    return math.exp(-math.pi * xi / math.sqrt(1.0 - xi * xi))


def damping_for_overshoot(limit: float) -> float:
    """Smallest xi [-] whose overshoot is at most ``limit`` [-] (0 <= limit < 1).

    Notes: inverting overshoot(): with L = -ln(limit), xi = L / sqrt(pi^2 + L^2); a limit
    of 0 needs xi = 1 (no overshoot).
    """
    if limit <= 0.0:
        return 1.0
    big_l = -math.log(limit)
    return big_l / math.sqrt(math.pi**2 + big_l**2)


def _bisect(f, lo: float, hi: float, iterations: int = 80) -> float:
    """Root of f in [lo, hi] where f(lo) > 0 >= f(hi). Plain bisection: keeps scipy off the fast path."""
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        if f(mid) > 0.0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


@lru_cache(maxsize=4096)
def normalised_response_time(xi: float, band: float = SETTLING_BAND) -> float:
    """Exact 5 % response time times wn: tau_r = t_r * wn [-], any xi > 0 (paper eq 5 exact).

    t_r is the time after which the step response stays within 1 -+ band (paper 4.1.1:
    "enters, without going out"). Underdamped, the extrema at tau_k = k pi / sqrt(1-xi^2)
    deviate from 1 by -(-M)^k, M the overshoot; the response leaves the band for the last
    time between the last extremum outside it and the next one, where it is monotone, so
    a bisection there is exact. Overdamped the response is monotone. The paper's
    approximation wn = 2.9 / t_r at xi = 0.7 is this function's value at 0.7 (a test).
    """
    if xi <= 0.0:
        raise ValueError("damping must be positive")
    if xi < 1.0:
        w = math.sqrt(1.0 - xi * xi)
        # k: the last extremum outside the band, the least k >= 0 with M^(k+1) <= band, in
        # closed form with ln M = -pi xi / w taken exactly (a loop on M^k never ends where
        # M rounds to 1, at xi = 1e-300; this is the same k for every xi, and bounded time)
        k = max(0, math.ceil(math.log(band) * w / (-math.pi * xi)) - 1)
        if k > 0 and math.exp(-math.pi * xi / w * k) <= band:  # rounding of the ceil: M^k already inside
            k -= 1
        sign = 1.0 if k % 2 else -1.0  # deviation at extremum k: +M, -M^2, +M^3 ...
        lo = k * math.pi / w
        hi = (k + 1) * math.pi / w
        if k == 0:
            return _bisect(lambda t: (1.0 - band) - step_response(t, xi), 0.0, hi)
        return _bisect(lambda t: sign * (step_response(t, xi) - 1.0) - band, lo, hi)
    # overdamped, the slow pole -xi + sqrt(xi^2 - 1) ~ -1/(2 xi) sets the time: ln(1/band) 2 xi,
    # reached within 1100 doublings for any finite xi (2^1100 is beyond the float range)
    hi = 1.0
    for _ in range(1100):
        if step_response(hi, xi) >= 1.0 - band:
            return _bisect(lambda t: (1.0 - band) - step_response(t, xi), 0.0, hi)
        hi *= 2.0
    raise ValueError(f"no finite response time at damping {xi:g}")


def response_time(wn: float, xi: float) -> float:
    """Exact 5 % response time t_r [s] of the model (paper eq 5 exact; eq 5 is 2.9/wn at 0.7)."""
    return normalised_response_time(xi) / wn


def step_peak_acceleration(x0: float, wn: float) -> float:
    """Largest acceleration [m/s^2 or rad/s^2] of the linear step response: x0 wn^2, at t = 0 (paper eq 6).

    x0 [m or rad] step size, wn [rad/s]. Notes: y'' = wn^2 (x* - y) - 2 xi wn y' is largest
    at t = 0, where y = y' = 0 (for an underdamped model; overdamped likewise, it decays).
    """
    return abs(x0) * wn * wn


def step_peak_speed(x0: float, wn: float, xi: float) -> float:
    """Largest speed [m/s or rad/s] of the linear step response (paper eq 7, exact for any xi).

    Underdamped, y' = x0 wn exp(-xi wn t) sin(wd t) / sqrt(1-xi^2) peaks at wd t = acos xi,
    where it is x0 wn exp(-xi acos(xi) / sqrt(1-xi^2)) (0.46 x0 wn at xi = 0.7, the
    paper's constant). Critically damped: x0 wn / e. Overdamped, y' = x0 s1 s2
    (e^{s2 t} - e^{s1 t}) / (s2 - s1) peaks at t = ln(s1/s2) / (s2 - s1).
    """
    x0 = abs(x0)
    if xi < 1.0:
        return x0 * wn * math.exp(-xi * math.acos(xi) / math.sqrt(1.0 - xi * xi))
    if xi == 1.0:
        return x0 * wn / math.e
    q = math.sqrt(xi * xi - 1.0)
    s1, s2 = -xi + q, -xi - q  # normalised poles
    t = math.log(s1 / s2) / (s2 - s1)
    return x0 * wn * s1 * s2 * (math.exp(s2 * t) - math.exp(s1 * t)) / (s2 - s1)


# ---- bounds on speed and acceleration (paper eq 8-11) ---------------------------------------


def harmonic_speed(amplitude: float, omega: float) -> float:
    """Speed amplitude [m/s or rad/s] of a sine demand x0 sin(omega t): x0 omega (paper eq 8).

    Notes: the paper writes beta0 wn but computes beta0 2 pi f with f the highest frequency
    of the table (4.4 deg/s for 0.1 deg at 7 Hz); the demand's speed is x0 omega. The
    output's is x0 |G| omega, no larger while |G| <= 1.
    """
    return abs(amplitude) * omega


def harmonic_acceleration(amplitude: float, omega: float) -> float:
    """Acceleration amplitude [m/s^2 or rad/s^2] of a sine demand: x0 omega^2 (paper eq 9)."""
    return abs(amplitude) * omega * omega


def step_acceleration_bound(x0: float, tm: float) -> float:
    """Least acceleration [m/s^2 or rad/s^2] to move x0 [m or rad] in tm [s]: 4 x0 / tm^2 (paper eq 10).

    Notes: the optimistic bang-bang profile of fig 10, accelerating for tm/2 then braking:
    x0 = A (tm/2)^2. Its speed peak is A tm / 2 (second half of eq 10).
    """
    return 4.0 * abs(x0) / (tm * tm)


def step_speed_bound(x0: float, tm: float, a_max: float) -> float:
    """Least speed [m/s or rad/s] to move x0 in tm [s] at acceleration a_max (paper eq 11).

    Notes: the trapezoidal profile of fig 11, ramps of V/A, coasting between, covers
    x0 = V tm - V^2/A; its smaller root is V = A (tm - sqrt(tm^2 - 4 x0/A)) / 2. Needs
    a_max >= 4 x0/tm^2 (eq 10), else the step cannot be made in tm at all.
    """
    x0 = abs(x0)
    disc = tm * tm - 4.0 * x0 / a_max
    if disc < 0.0:
        if disc > -1e-12 * tm * tm:  # a_max is this step's own eq 10 bound, up to rounding
            disc = 0.0
        else:
            raise ValueError("acceleration below the eq (10) bound of this step")
    return a_max * (tm - math.sqrt(disc)) / 2.0


# ---- motor limits on the harmonic amplitude (paper eq 2-4) ----------------------------------

NONLINEAR_FACTOR = 4.0 / math.pi  # paper eq 4: the first harmonic of a saturated (square) signal


def current_limited_amplitude(omega: float, accel_limit: float, nonlinear: bool = False) -> float:
    """Largest position amplitude [m or rad] at omega [rad/s] under an acceleration limit (paper eq 2, 4).

    accel_limit = K_m I_max / J reflected to the output [m/s^2 or rad/s^2] (load torque
    neglected). Linear limit a/omega^2; the saturated response reaches 4/pi more (eq 4).
    """
    return (NONLINEAR_FACTOR if nonlinear else 1.0) * accel_limit / (omega * omega)


def voltage_limited_amplitude(omega: float, speed_limit: float, nonlinear: bool = False) -> float:
    """Largest position amplitude [m or rad] at omega [rad/s] under a speed limit (paper eq 3, 4).

    speed_limit = U_max / K_m reflected to the output [m/s or rad/s] (winding R and L
    neglected beside the back-EMF). Linear limit v/omega; saturated, 4/pi more (eq 4).
    """
    return (NONLINEAR_FACTOR if nonlinear else 1.0) * speed_limit / omega
