"""Filter (paper 4.1.2, 4.2.1): the position through the spec's saturated second-order model, or differences.

The model's speed and acceleration limits are handed in (emaspec.analyses.verification
.FilterLimits: the spec's stated limits, the verified model limits, or none, never limits
the verification shows to miss a requirement), in the dynamics frame; where the dynamics
are stated at the actuator and the record is at the hinge, they are carried to the hinge
by the reduction ratio at zero deflection (the model's wn and xi are the same in both
frames). Without the filter, speed and acceleration are second-order differences of
the position: central inside the record, one-sided of second order at its two ends
(v_0 = (-3 x_0 + 4 x_1 - x_2) / 2dt, a_0 = (2 x_0 - 5 x_1 + 4 x_2 - x_3) / dt^2), so a
record cut into files, or one cycle repeated, travels the distance the whole record does.
"""

from __future__ import annotations

import numpy as np

from emaspec.errors import UsageError
from emaspec.spec.model import ProfileRef, Spec


def dynamic_filter(spec: Spec, ref: ProfileRef, dynamics, limits, ratio_at_zero: float | None, step: float):
    """The saturated-model filter at the record's ``step`` [s] (emaspec.physics.saturated_kernel), or None.

    None when the profile asks for no adaptation or the spec's dynamics give no feasible
    model. ``limits``: the FilterLimits to use (speed [m/s or rad/s], acceleration, in the
    dynamics frame). ``ratio_at_zero`` [m/rad or rad/rad] is the mechanism's lambda at
    beta = 0 for a record at the hinge (None otherwise). The filter's ``vm`` and ``am`` are
    the limits in the record's frame.
    """
    result = dynamics
    if not ref.adapt.dynamics or result is None or result.natural_frequency is None or not result.feasible:
        return None
    if limits is None:
        raise UsageError(f"profile {ref.id}: the dynamic filter needs its speed and acceleration limits")
    from emaspec.physics.saturated_kernel import ProfileFilter

    v, a = limits.speed, limits.acceleration
    if ref.at == "hinge" and spec.dynamics.at == "actuator" and ratio_at_zero is not None:
        lam0 = abs(ratio_at_zero)
        v, a = v / lam0, a / lam0
    return ProfileFilter(result.natural_frequency.value, result.damping.value, v, a, step)


class Differences:
    """Second-order differences of a chunked record (module docstring), carried across chunks.

    Each chunk is differenced with the last three samples of the one before and the first three
    of the one after (``after``; None for the record's last chunk): inside the record every
    sample gets the central formulas, only the record's ends the one-sided ones.
    """

    def __init__(self) -> None:
        self.tail = np.zeros(0)

    def __call__(self, x: np.ndarray, dt: float, after: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
        x = np.asarray(x, dtype=float)
        n, before = x.size, self.tail
        ext = np.concatenate((before, x, after if after is not None else np.zeros(0)))
        lo = before.size
        self.tail = ext[max(lo + n - 3, 0) : lo + n].copy()
        if ext.size < 2:
            return np.zeros(n), np.zeros(n)
        v = np.gradient(ext, dt, edge_order=2 if ext.size >= 3 else 1)
        a = np.zeros(ext.size)
        if ext.size >= 3:
            # the ends' one-sided formulas as sums of differences from the end sample (the same
            # weights): a position that stays put then gives exactly zero there, as the central
            # formulas do inside (-3 x0 + 4 x1 - x2 rounds to ~1e-18 for x = 0.002, and eq 19's
            # ratio range then reached 5.8e17 on a record that never moves)
            d = ext[1:3] - ext[0], ext[-2:-4:-1] - ext[-1]
            v[0] = (4.0 * d[0][0] - d[0][1]) / (2.0 * dt)
            v[-1] = (d[1][1] - 4.0 * d[1][0]) / (2.0 * dt)
            a[1:-1] = (ext[2:] - 2.0 * ext[1:-1] + ext[:-2]) / (dt * dt)
            if ext.size >= 4:
                a[0] = (-5.0 * (ext[1] - ext[0]) + 4.0 * (ext[2] - ext[0]) - (ext[3] - ext[0])) / (dt * dt)
                a[-1] = (-5.0 * (ext[-2] - ext[-1]) + 4.0 * (ext[-3] - ext[-1]) - (ext[-4] - ext[-1])) / (dt * dt)
            else:
                a[0], a[-1] = a[1], a[1]
        return v[lo : lo + n], a[lo : lo + n]
