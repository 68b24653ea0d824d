"""The power module's junction temperature over a mission and its thermal cycles (paper section 2).

The paper: "gradual degradation depends on thermo-mechanical cycling". The junction temperature
history is streamed, sample by sample, and only its reversals are kept:

- current: I = |T| / K_m (paper eq 2's torque balance, T = K_m I), the motor torque
  T = |F| k / eta + J |a| / k for the output load F [N or N*m] and acceleration a through the
  transmission (k [m/rad], eta [-]; emaspec.physics.motor) and the rotor inertia J [kg*m^2]. The load's
  sign convention is not the power flow's, so both terms add as magnitudes: on the safe side.
- losses of the most loaded switch: P = V_0 I + r I^2 + f_sw E_sw I / I_ref [W]
  (emaspec.physics.power_electronics.switch_losses): one switch carrying I all the time, the held
  load's case; at speed the phase current alternates at p omega / (2 pi) and a switch's mean loss is
  lower, so this bounds it.
- junction: the Foster network, each cell integrated exactly for losses held over the step (ZOH):
  T_i[k+1] = T_i[k] e^(-dt/tau_i) + R_i P[k] (1 - e^(-dt/tau_i)); T_j = T_c + sum T_i, T_c the
  coolant [K]. Each flight starts at rest (T_i = 0): the ground time between flights is hours, the
  network's slowest tau seconds. The rest point at the flight's start is the series' first point,
  so the cool-down between flights is the joint of two flights' residues.
- cycles: rainflow (ASTM E1049-85, emaspec.physics.rainflow's three-point rule with its residues
  kept open across flights) on (T_j, t) reversals: a cycle of points (x1, t1), (x2, t2) has the swing
  dT_j = |x2 - x1| [K], the mean (x1 + x2) / 2, the minimum min(x1, x2) and the heating time
  t_on = |t2 - t1| [s], half the cycle's duration (the rise from one extreme to the other).
- cycles to failure N_f by the stated lifetime model (emaspec.physics.power_electronics: CIPS 2008
  with dT_j, T_j,min and t_on; LESIT with dT_j and T_j,mean; Coffin-Manson A dT^-n), and
  Palmgren-Miner D = sum n_i / N_f,i, summed in the cycles' order (the same bits for any chunking).

CIPS 2008's heating time is held at its fit's upper edge, 15 s (Bayerer et al. tested 1-15 s): a
cycle's half duration can be a flight (the rest-to-peak swing), but the junction settles in a few of
the network's slowest tau, and the fit's t_on^-0.463 extrapolated to hours would make the heating
time, not the swing, decide the damage.

Bounded memory: the state is the Foster cells, the last sample and direction, and the rainflow
stack of (T_j, t) reversals; the history itself is never kept. A flight's count merges with the
next one's in the mission's order (``merge``) and repeats ``n`` times (``repeated``) as
emaspec.physics.rainflow's counts do.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from emaspec import native
from emaspec.physics.power_electronics import BOLTZMANN, CIPS08, CIPS_HEATING, LESIT

MODELS = {"CIPS2008": 0, "LESIT": 1, "CoffinManson": 2}
_CIPS_MAX = CIPS_HEATING[1]
SWING_BIN = 1.0  # [K] width of the swing classes of the cycle table
MEAN_BIN = 5.0  # [K] width of the mean-temperature classes, from 0 degC (the datasheets' degC)
ZERO_CELSIUS = 273.15  # [K]
SWING_BINS = 256  # swings of 256 K and more go to the last class
# state slots
J_N, J_X, J_T, J_D, J_SIZE, J_FLOOR, J_DAMAGE, J_TMAX, J_TMIN, J_LAST_T = range(10)
STATE_SIZE = 10


@dataclass(frozen=True)
class JunctionModel:
    """What turns an output load into a junction temperature: the current per load, the losses, the network.

    ``per_load`` [A/N or A/(N*m)] = k / (eta K_m); ``per_accel`` [A s^2/m or A s^2/rad] = J / (k K_m);
    losses ``v0`` [V], ``r_on`` [ohm], ``switching`` [W/A] = f_sw E_sw / I_ref; the Foster cells
    ``resistances`` [K/W], ``time_constants`` [s]; ``coolant`` [K]; the lifetime ``model`` (MODELS)
    with ``params`` (CIPS 2008: wire current [A], voltage class [V], wire diameter [m]; Coffin-Manson:
    A [-], n [-]).
    """

    per_load: float
    per_accel: float
    v0: float
    r_on: float
    switching: float
    resistances: tuple[float, ...]
    time_constants: tuple[float, ...]
    coolant: float
    model: str = "CIPS2008"
    params: tuple[float, ...] = ()

    def constants(self) -> np.ndarray:
        """The kernel's constants: model code, then its coefficients (module docstring)."""
        if self.model == "CIPS2008":
            wire, volts, diam = self.params or (10.0, 600.0, 300e-6)
            c = CIPS08
            factor = c["K"] * wire ** c["b4"] * (volts / 100.0) ** c["b5"] * (diam * 1e6) ** c["b6"]
            return np.array([0.0, factor, c["b1"], c["b2"], c["b3"]])
        if self.model == "LESIT":
            return np.array([1.0, LESIT["A"], LESIT["alpha"], LESIT["Ea"] / BOLTZMANN, 0.0])
        a, n = self.params
        return np.array([2.0, a, -n, 0.0, 0.0])


_P, _I, _F = native.PTR, native.I64, native.F64
_LIB = native.load(
    "junction",
    {
        "em_junction_life": (_F, (_P, _F, _F, _F, _F, _F, _P)),
        "em_junction_push_last": (_I, (_F, _F, _P, _P, _I, _P, _P, _F, _P, _I, _P)),
        "em_junction_feed": (_I, (_P, _P, _I, _F, _F, _P, _P, _P, _P, _I, _P, _F, _P, _P, _I, _P, _P, _I)),
        "em_junction_closed": (_I, (_P, _P, _I, _P, _F, _P, _P, _I, _P, _P, _I, _P)),
    },
)


def _counted(k: int) -> int:
    """The kernel's count, or the error it stopped on (it never writes past the arrays it is given)."""
    if k == -3:
        raise ZeroDivisionError("division by zero")  # a cycle of no life: 1 / N_f, as Python's 1.0 / 0.0
    if k < 0:
        room = "stack" if k == -2 else "out array"
        raise RuntimeError(f"junction: the {room} given to the kernel is too small for the cycles counted")
    return k


def _constants(c) -> np.ndarray:
    c = np.ascontiguousarray(c, dtype=np.float64)
    if c.shape != (5,):
        raise ValueError(f"the lifetime constants are 5 numbers (JunctionModel.constants), got {c.shape}")
    return c


def _rows(out: np.ndarray) -> int:
    """The row stride of a cycles array out[4, k] (C-contiguous, row-major)."""
    if out.ndim != 2 or out.shape[0] != 4:
        raise ValueError(f"the cycles array is out[4, k], got {out.shape}")
    return out.shape[1]


def _feed(load, accel, k0, dt, m, res, decay, cells, c, sv, st, state, out) -> int:
    """Samples of the output load [N] and acceleration into the junction temperature and its count.

    m: per_load, per_accel, v0, r_on, switching, coolant. The losses of the record's sample k (k0 before
    this chunk) are held over [k dt, (k + 1) dt]; T_j at the step's end is the series' point then.
    Cycles go to out[:, k] (their number is returned; room for state[J_SIZE] + load.size cycles), the
    stack sv, st needs room for state[J_SIZE] + load.size + 1 points (C: emaspec/native/junction.c).
    """
    cells_n = cells.shape[0]
    if accel.shape[0] < load.shape[0] or res.shape[0] < cells_n or decay.shape[0] < cells_n or m.shape[0] != 6:
        raise ValueError("junction: the kernel's arrays do not match (accel as load, res and decay as cells, m 6)")
    return _counted(
        _LIB.em_junction_feed(
            native.ptr(load),
            native.ptr(accel),
            load.shape[0],
            float(k0),
            float(dt),
            native.ptr(m),
            native.ptr(res),
            native.ptr(decay),
            native.ptr(cells),
            cells_n,
            native.ptr(_constants(c)),
            _CIPS_MAX,
            native.ptr(sv),
            native.ptr(st),
            min(sv.shape[0], st.shape[0]),
            native.ptr(state),
            native.ptr(out),
            _rows(out),
        )
    )


def _closed(values, times, c, state, out) -> tuple[int, np.ndarray, np.ndarray]:
    """Residue points (joined in order) as samples into an empty count: the cycles they close, the
    rest frozen; the reversals taken again (a joint that is no reversal goes).

    Returns (cycles written to out[:, k], the stack's values, its times); C: emaspec/native/junction.c.
    """
    if times.shape[0] < values.shape[0]:
        raise ValueError("junction: a residue has a time for each value")
    sv = np.empty(values.shape[0] + 2)
    st = np.empty(values.shape[0] + 2)
    size = np.zeros(1, dtype=np.int64)
    k = _counted(
        _LIB.em_junction_closed(
            native.ptr(values),
            native.ptr(times),
            values.shape[0],
            native.ptr(_constants(c)),
            _CIPS_MAX,
            native.ptr(state),
            native.ptr(out),
            _rows(out),
            native.ptr(sv),
            native.ptr(st),
            sv.shape[0],
            native.ptr(size, "int64"),
        )
    )
    n = int(size[0])
    return k, sv[:n].copy(), st[:n].copy()


@dataclass(eq=False)
class JunctionCount:
    """A streamed junction-temperature count of one flight, or of flights merged in order (module docstring).

    ``damage`` [-] of the closed cycles, ``hist`` [swing class, mean class] cycles (SWING_BIN wide
    from 0 K, MEAN_BIN wide from 0 degC), ``longest`` [s] the largest heating time per class; ``residue`` the open
    reversals (T_j [K], t [s] from the start of the record), ``duration`` [s] of the record.
    """

    model: JunctionModel
    damage: float = 0.0
    hist: dict = field(default_factory=dict)  # (swing class, mean class) -> [cycles, longest t_on]
    residue: tuple[np.ndarray, np.ndarray] = field(default_factory=lambda: (np.zeros(0), np.zeros(0)))
    duration: float = 0.0
    highest: float = -math.inf  # [K] hottest junction
    lowest: float = math.inf
    finished: bool = False
    _state: np.ndarray | None = field(default=None, repr=False)
    _cells: np.ndarray | None = field(default=None, repr=False)
    _sv: np.ndarray = field(default_factory=lambda: np.zeros(64), repr=False)
    _st: np.ndarray = field(default_factory=lambda: np.zeros(64), repr=False)
    _steps: int = 0  # samples so far: times are k dt from the integer k (the same for any chunking)
    _dt: float = 0.0

    def add(self, load: np.ndarray, accel: np.ndarray, dt: float) -> None:
        """The next samples of one flight (any chunk size): the output load and acceleration, step dt [s]."""
        m = self.model
        if self._state is None:
            self._state = np.zeros(STATE_SIZE)
            self._state[J_N], self._state[J_X] = 1.0, m.coolant  # the rest point at t = 0
            self._state[J_TMAX], self._state[J_TMIN] = m.coolant, m.coolant
            self._cells = np.zeros(len(m.resistances))
        load = np.ascontiguousarray(load, dtype=np.float64)
        accel = np.ascontiguousarray(accel, dtype=np.float64)
        if load.size == 0:
            return
        size = int(self._state[J_SIZE])
        need = size + load.size + 3
        if self._sv.size < need:
            n = max(need, 2 * self._sv.size)
            sv, st = np.empty(n), np.empty(n)
            sv[:size], st[:size] = self._sv[:size], self._st[:size]
            self._sv, self._st = sv, st
        tau = np.array(m.time_constants)
        coeffs = np.array([m.per_load, m.per_accel, m.v0, m.r_on, m.switching, m.coolant])
        out = np.empty((4, need))  # a push can close cycles of the points already on the stack too
        k = _feed(
            load,
            accel,
            float(self._steps),
            dt,
            coeffs,
            np.array(m.resistances),
            np.exp(-dt / tau),
            self._cells,
            m.constants(),
            self._sv,
            self._st,
            self._state,
            out,
        )
        self._steps += load.size
        self._dt = dt
        self._bin(out[:, :k])

    def finish(self) -> None:
        """The flight's end: its last point a reversal; the residue stays open (``merge``, ``final``)."""
        if self.finished:
            return
        s = self._state
        if s is not None:
            size, floor = int(s[J_SIZE]), int(s[J_FLOOR])
            out = np.empty((4, size + 2))  # the last point can close cycles of every point on the stack
            c = self.model.constants()
            size, floor, k = _push_last(s[J_X], s[J_T], self._sv, self._st, size, floor, c, out, s)
            self._bin(out[:, :k])
            self.residue, pairs = _compressed(self._sv[:size].copy(), self._st[:size].copy(), c)
            self._bin(pairs)
            self.damage = float(s[J_DAMAGE]) + _damage(pairs, c)
            self.highest, self.lowest = float(s[J_TMAX]), float(s[J_TMIN])
        self.duration = (self._steps + 1) * self._dt  # the next record's rest point one step after the last sample
        self._sv = self._st = np.zeros(0)
        self.finished = True

    def _bin(self, cycles: np.ndarray) -> None:
        if cycles.shape[1] == 0:
            return
        i = np.minimum((cycles[0] / SWING_BIN).astype(np.int64), SWING_BINS - 1)
        j = np.floor((cycles[1] - ZERO_CELSIUS) / MEAN_BIN).astype(np.int64)
        low = int(j.min())
        # one integer a class (a 2-D unique sorts rows: 10x slower, the reduction's slowest step once)
        keys, where = np.unique((j - low) * SWING_BINS + i, return_inverse=True)
        n = np.bincount(where, weights=cycles[3], minlength=keys.size)  # counts 1 and 0.5: exact sums
        longest = np.zeros(keys.size)
        np.maximum.at(longest, where, cycles[2])
        for key, cn, cl in zip(keys.tolist(), n.tolist(), longest.tolist(), strict=True):
            b, a = divmod(key, SWING_BINS)
            cell = self.hist.setdefault((a, b + low), [0.0, 0.0])
            cell[0] += cn
            cell[1] = max(cell[1], cl)

    def _copy(self, damage: float, hist: dict) -> JunctionCount:
        return JunctionCount(self.model, damage, {k: list(v) for k, v in hist.items()}, finished=True)

    def _joined(self, other: JunctionCount, factor: float) -> JunctionCount:
        out = self._copy(self.damage + factor * other.damage, self.hist)
        for key, (n, t) in other.hist.items():
            cell = out.hist.setdefault(key, [0.0, 0.0])
            cell[0] += factor * n
            cell[1] = max(cell[1], t)
        out.highest, out.lowest = max(self.highest, other.highest), min(self.lowest, other.lowest)
        return out

    def _close(self, values: np.ndarray, times: np.ndarray) -> tuple[float, np.ndarray, tuple]:
        """(damage, cycles, residue) of residue points joined in order."""
        state = np.zeros(STATE_SIZE)
        out = np.empty((4, values.size + 2))
        c = self.model.constants()
        k, rv, rt = _closed(values, times, c, state, out)
        (rv, rt), pairs = _compressed(rv, rt, c)
        return float(state[J_DAMAGE]) + _damage(pairs, c), np.concatenate((out[:, :k], pairs), axis=1), (rv, rt)

    def merge(self, other: JunctionCount) -> JunctionCount:
        """This record, then ``other`` (both finished): the count of the two in a row."""
        out = self._joined(other, 1.0)
        out.duration = self.duration + other.duration
        (av, at), (bv, bt) = self.residue, other.residue
        if av.size and bv.size:
            joined = np.concatenate((at, bt + self.duration))
            damage, cycles, out.residue = self._close(np.concatenate((av, bv)), joined)
            out.damage += damage
            out._bin(cycles)
        else:
            out.residue = (av, at) if av.size else (bv, bt + self.duration)
        return out

    def repeated(self, n: int) -> JunctionCount:
        """The record ``n`` times in a row: n times its cycles, and what its residue closes with itself.

        As emaspec.physics.rainflow.Rainflow.repeated: from the copy whose join leaves the residue's
        values unchanged on, each further copy closes the same cycles (the same swings, means and heating
        times: they lie between one copy's tail and the next's head); the residue's tail then moves
        one record later a copy (its points whose time moved).
        """
        n = int(n)
        out = self._joined(self._copy(0.0, {}), 0.0)
        out.damage, out.hist = self.damage * n, {k: [v[0] * n, v[1]] for k, v in self.hist.items()}
        out.duration, out.residue = self.duration * n, self.residue
        if n < 2 or self.residue[0].size < 2:
            return out
        (rv, rt), (qv, qt) = self.residue, self.residue
        done, span = 1, self.duration
        while done < n:
            damage, cycles, (av, at) = self._close(np.concatenate((qv, rv)), np.concatenate((qt, rt + done * span)))
            stable = np.array_equal(av, qv)
            if not stable and done > 8:  # the derivation says two copies; never loop n times
                raise RuntimeError(f"the junction residue of a record repeated {done} times is still changing")
            times = (n - done) if stable else 1
            if stable:
                at = at + (at - qt > 0.5 * span) * ((times - 1) * span)
            out.damage += damage * times
            once = self._copy(0.0, {})
            once._bin(cycles)
            for key, (c, t) in once.hist.items():
                cell = out.hist.setdefault(key, [0.0, 0.0])
                cell[0] += c * times
                cell[1] = max(cell[1], t)
            done += times
            qv, qt = av, at
        out.residue = (qv, qt)
        return out

    def final(self) -> JunctionCount:
        """The end of the life: the residue's ranges as half cycles."""
        out = self._joined(self._copy(0.0, {}), 0.0)
        out.duration = self.duration
        v, t = self.residue
        if v.size >= 2:
            swing, mean = np.abs(np.diff(v)), 0.5 * (v[:-1] + v[1:])
            low, t_on = np.minimum(v[:-1], v[1:]), np.abs(np.diff(t))
            c = self.model.constants()
            for s, mn, lo, tn in zip(swing.tolist(), mean.tolist(), low.tolist(), t_on.tolist(), strict=True):
                out.damage += 0.5 / life(c, s, mn, lo, tn)
            out._bin(np.stack((swing, mean, t_on, np.full(swing.size, 0.5))))
        out.residue = (np.zeros(0), np.zeros(0))
        return out

    def classes(self) -> list[tuple[float, float, float, float]]:
        """(swing class upper edge [K], mean class centre [K], cycles, longest t_on [s]), largest swing first."""
        rows = [
            ((a + 1) * SWING_BIN, ZERO_CELSIUS + (b + 0.5) * MEAN_BIN, n, t) for (a, b), (n, t) in self.hist.items()
        ]
        return sorted(rows, key=lambda r: (-r[0], r[1]))

    @property
    def cycles(self) -> float:
        return float(sum(v[0] for v in self.hist.values()))


def life(c, swing: float, mean: float, low: float, t_on: float) -> float:
    """N_f [-] of one cycle by the model of ``c`` (JunctionModel.constants): dT_j, T_j,mean, T_j,min [K], t_on [s].

    The kernels' formula (C: emaspec/native/junction.c): CIPS 2008 K dT^b1 exp(b2 / T_min) t_on^b3
    (I^b4 V^b5 D^b6 in c[1], t_on held at CIPS_HEATING's upper edge), LESIT A dT^alpha exp(E_a / (k_B T_m)),
    Coffin-Manson A dT^-n; infinite for no swing.
    """
    zero = np.zeros(1, dtype=np.int64)
    n_f = _LIB.em_junction_life(native.ptr(_constants(c)), swing, mean, low, t_on, _CIPS_MAX, native.ptr(zero, "int64"))
    if zero[0]:
        raise ZeroDivisionError("division by zero")  # a zero temperature in the model's exp(E / T)
    return float(n_f)


def _compressed(values: np.ndarray, times: np.ndarray, c) -> tuple[tuple[np.ndarray, np.ndarray], np.ndarray]:
    """The residue with each repeated pair x, y, x, y kept once, each pair taken out a full cycle (its
    swing, mean and heating time |t_y - t_x|): emaspec.physics.rainflow._compressed, with times.
    Where the whole range recurs exactly (every flight starts at rest, at the coolant), a residue of
    bounded length however many times a record repeats."""
    v: list[float] = []
    t: list[float] = []
    pairs: list[tuple[float, float, float, float]] = []
    for p, tp in zip(values.tolist(), times.tolist(), strict=True):
        v.append(p)
        t.append(tp)
        if len(v) >= 4 and v[-1] == v[-3] and v[-2] == v[-4]:
            x, y = v.pop(), v.pop()
            tx, ty = t.pop(), t.pop()
            pairs.append((abs(y - x), 0.5 * (x + y), abs(tx - ty), 1.0))
    cycles = np.array(pairs, dtype=float).reshape(-1, 4).T
    return (np.array(v), np.array(t)), cycles


def _damage(cycles: np.ndarray, c) -> float:
    """sum n / N_f of cycles (rows swing, mean, t_on, count); the minimum is mean - swing / 2."""
    total = 0.0
    for s, m, tn, n in cycles.T.tolist():
        total += n / life(c, s, m, m - 0.5 * s, tn)
    return total


def _push_last(p, tp, sv, st, size, floor, c, out, state) -> tuple[int, int, int]:
    """The record's last point pushed as a reversal (JunctionCount.finish): (size, floor, cycles written).

    Cycles go to out[:, k] (room for size + 2); C: emaspec/native/junction.c.
    """
    size_floor = np.array([size, floor], dtype=np.int64)
    k = _counted(
        _LIB.em_junction_push_last(
            float(p),
            float(tp),
            native.ptr(sv),
            native.ptr(st),
            min(sv.shape[0], st.shape[0]),
            native.ptr(size_floor, "int64"),
            native.ptr(_constants(c)),
            _CIPS_MAX,
            native.ptr(out),
            _rows(out),
            native.ptr(state),
        )
    )
    return int(size_floor[0]), int(size_floor[1]), k
