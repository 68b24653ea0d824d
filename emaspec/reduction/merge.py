"""Merge: every profile's partial results over the life, each profile times its ``count``.

The accumulators merge associatively, so the life totals do not depend on the order of
the profiles (nor, for a worker pool, on how the profiles were split).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from emaspec.output.reduced import MAX_SERIES
from emaspec.physics.architecture import front_indices
from emaspec.physics.rainflow import Rainflow
from emaspec.reduction.accumulate import DamageSums, DynamicLoadSums, ProfileResult, _Extremes


@dataclass(frozen=True)
class Life:
    """The mission over the life: damage accumulators, extremes and severe points of every profile."""

    fatigue: DamageSums
    wear: DamageSums
    extremes: _Extremes
    dynamic_load: DynamicLoadSums
    load_cycles: Rainflow
    stroke_cycles: Rainflow
    # severe points (paper eq 19): acceleration, load, speed at the actuator, and the profile of each
    acceleration: np.ndarray
    force: np.ndarray
    speed: np.ndarray
    profile: tuple[str, ...]


def merge_life(results: list[ProfileResult]) -> Life:
    """Every profile scaled by its count, merged."""
    life_fat = life_wear = life_ext = None
    dynamic, load_cycles, stroke_cycles = DynamicLoadSums(0.0, 0.0), Rainflow(), Rainflow()
    for r in results:
        fat, wear = r.fatigue.scaled(r.ref.count), r.wear.scaled(r.ref.count)
        life_fat = fat if life_fat is None else life_fat.merge(fat)
        life_wear = wear if life_wear is None else life_wear.merge(wear)
        life_ext = r.extremes if life_ext is None else life_ext.merge(r.extremes)
        dynamic = dynamic.merge(r.dynamic_load.scaled(r.ref.count))
        load_cycles = load_cycles.merge(r.load_cycles.scaled(r.ref.count))
        stroke_cycles = stroke_cycles.merge(r.stroke_cycles.scaled(r.ref.count))
    a, f, v, who = _severe_points(results)
    return Life(life_fat, life_wear, life_ext, dynamic, load_cycles, stroke_cycles, a, f, v, who)


def _severe_points(results: list[ProfileResult]):
    """The mission's severe points over every profile: the fronts of their fronts, and the fastest point."""
    parts = [(r.ref.id, *r.severe.points()) for r in results]
    a = np.concatenate([p[1] for p in parts])
    f = np.concatenate([p[2] for p in parts])
    v = np.concatenate([p[3] for p in parts])
    who = np.concatenate([np.full(p[1].size, p[0], dtype=object) for p in parts])
    keep = front_indices(a, f)
    fastest = int(np.argmax(np.abs(v)))
    keep = np.unique(np.append(keep, fastest))
    if keep.size > MAX_SERIES:  # a front this long is rare; keep an even subset and the fastest
        keep = np.unique(np.append(keep[np.linspace(0, keep.size - 1, MAX_SERIES - 1).astype(int)], fastest))
    return a[keep], f[keep], v[keep], tuple(str(x) for x in who[keep])
