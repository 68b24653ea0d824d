"""Filter (paper 4.1.2, 4.2.1): the position through the spec's saturated second-order model, or differences.

The model's speed and acceleration limits are handed in (emaspec.analyses.verification
.FilterLimits: the spec's stated limits, the verified model limits, or none, never limits
the verification shows to miss a requirement), in the dynamics frame; where the dynamics
are stated at the actuator and the record is at the hinge, they are carried to the hinge
by the reduction ratio at zero deflection (the model's wn and xi are the same in both
frames). Without the filter, speed and acceleration are backward differences of the
position (first order; the first two samples of a record get 0).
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
    """Backward differences carried across chunks: v_i = (x_i - x_{i-1})/dt, a_i = (v_i - v_{i-1})/dt."""

    def __init__(self) -> None:
        self.last_x: float | None = None
        self.last_v = 0.0

    def __call__(self, x: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
        prev = np.concatenate(([x[0] if self.last_x is None else self.last_x], x[:-1]))
        v = (x - prev) / dt
        prev_v = np.concatenate(([self.last_v], v[:-1]))
        a = (v - prev_v) / dt
        if self.last_x is None and a.size:
            a[0] = 0.0
            if a.size > 1:
                a[1] = 0.0
        self.last_x, self.last_v = float(x[-1]), float(v[-1])
        return v, a
