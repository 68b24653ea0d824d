"""``emaspec compare``: the paper's severity comparison of two specs (abstract, 4.1.2).

Every driver and reduced figure of A and B side by side, with their ratio B/A and which
is more severe. The direction of severity of each figure is stated once, here (and in the
README): ``+1`` a higher value is more severe (more speed, more damage), ``-1`` a lower
value is (a shorter allowed response time, a smaller allowed overshoot).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

# figure -> (direction of severity, unit, what it is)
SEVERITY: dict[str, tuple[int, str, str]] = {
    "natural_frequency": (+1, "rad/s", "bandwidth the dynamics need"),
    "max_speed": (+1, "m/s or rad/s", "speed the dynamics need"),
    "max_acceleration": (+1, "m/s^2 or rad/s^2", "acceleration the dynamics need"),
    "shortest_response_time": (-1, "s", "shortest 5 % response time allowed"),
    "smallest_overshoot": (-1, "-", "smallest overshoot allowed"),
    "highest_table_frequency": (+1, "Hz", "top of the harmonic table"),
    "actuator_stroke": (+1, "m or rad", "stroke"),
    "actuator_max_force": (+1, "N or N*m", "force the hinge requirements need"),
    "actuator_max_speed": (+1, "m/s or rad/s", "speed the hinge requirements need"),
    "actuator_max_acceleration": (+1, "m/s^2 or rad/s^2", "acceleration the hinge requirements need"),
    "peak_power": (+1, "W", "peak power F_max V_max"),
    "power_rate": (+1, "W/s", "power rate A_max F_max"),
    "life_fatigue_damage": (+1, "N^3 m", "rolling fatigue over the life (max side)"),
    "life_wear": (+1, "N m", "wear over the life (max side)"),
    "mission_max_force": (+1, "N or N*m", "largest load of the missions"),
    "mission_max_speed": (+1, "m/s or rad/s", "largest speed of the missions"),
    "filtered_rms_load": (+1, "N or N*m", "worst filtered RMS load (overheat)"),
    "equivalent_step_load": (+1, "N or N*m", "thermally equivalent stall load"),
}


@dataclass(frozen=True)
class Row:
    figure: str
    a: float | None
    b: float | None
    ratio: float | None  # b / a
    more_severe: str  # "A", "B", "equal", or "" where one side lacks it


def figures_of(path: Path, reduce: bool = True) -> tuple[dict[str, float], object]:
    """The comparable figures of one spec: its drivers, requirement aggregates, reduced figures."""
    from emaspec.reduction import reduce_spec
    from emaspec.runner import CheckOptions, compute_drivers

    d = compute_drivers(path, CheckOptions(), verify=False)
    out: dict[str, float] = {}
    if d.check.loaded is None or d.check.loaded.spec is None or any(f.level == "error" for f in d.check.findings):
        return out, d.check
    spec = d.check.loaded.spec
    if d.dynamics is not None:
        for drv in d.dynamics.drivers():
            if drv.name != "damping":
                out[drv.name] = drv.value
    if spec.dynamics and spec.dynamics.steps:
        out["shortest_response_time"] = min(s.response_time for s in spec.dynamics.steps)
        overs = [s.overshoot for s in spec.dynamics.steps if s.overshoot is not None]
        if overs:
            out["smallest_overshoot"] = min(overs)
    if spec.dynamics and spec.dynamics.harmonic:
        out["highest_table_frequency"] = max(b.to for b in spec.dynamics.harmonic.bands)
    for drv in d.kinematics.drivers if d.kinematics else ():
        out[drv.name] = drv.value
    if d.architecture is not None:
        out["peak_power"] = d.architecture.peak_power
        if d.architecture.power_rate is not None:
            out["power_rate"] = d.architecture.power_rate
    if reduce and spec.mission is not None:
        reduced = reduce_spec(spec, path, d.dynamics)
        r = reduced.mission
        out["life_fatigue_damage"] = max(r.fatigue.q_plus, r.fatigue.q_minus)
        out["life_wear"] = max(r.wear.q_plus, r.wear.q_minus)
        out["mission_max_force"] = r.extremes.max_force.value
        out["mission_max_speed"] = r.extremes.max_speed.value
        if r.equivalent_step is not None:
            out["equivalent_step_load"] = r.equivalent_step.load
        out["filtered_rms_load"] = max(p.thermal.rms_filtered for p in reduced.profiles if p.thermal)
    return out, d.check


def compare(a: dict[str, float], b: dict[str, float], rtol: float = 1e-9) -> list[Row]:
    """Rows of every figure either side has, in the order of SEVERITY."""
    rows = []
    for name, (direction, _, _) in SEVERITY.items():
        va, vb = a.get(name), b.get(name)
        if va is None and vb is None:
            continue
        if va is None or vb is None:
            rows.append(Row(name, va, vb, None, ""))
            continue
        ratio = vb / va if va != 0 else (math.inf if vb != 0 else 1.0)
        if math.isclose(va, vb, rel_tol=rtol, abs_tol=0.0):
            worse = "equal"
        else:
            worse = "B" if (vb > va) == (direction > 0) else "A"
        rows.append(Row(name, va, vb, ratio, worse))
    return rows


def _g(x: float | None) -> str:
    return "—" if x is None else f"{x:.5g}"


def to_markdown(a_name: str, b_name: str, rows: list[Row]) -> str:
    """A table fit for a pull-request comment."""
    worse = sum(r.more_severe == "B" for r in rows)
    lines = [
        f"### Severity: `{b_name}` against `{a_name}`",
        "",
        f"{worse} of {len(rows)} figures are more severe in `{b_name}`.",
        "",
        "| figure | A | B | B/A | more severe |",
        "|---|---|---|---|---|",
    ]
    for r in rows:
        mark = {"B": "**B**", "A": "A", "equal": "=", "": ""}[r.more_severe]
        lines.append(f"| {r.figure} ({SEVERITY[r.figure][1]}) | {_g(r.a)} | {_g(r.b)} | {_g(r.ratio)} | {mark} |")
    return "\n".join(lines) + "\n"


def to_text(a_name: str, b_name: str, rows: list[Row]) -> str:
    lines = [f"A: {a_name}", f"B: {b_name}", f"{'figure':<28} {'A':>12} {'B':>12} {'B/A':>9}  more severe"]
    for r in rows:
        lines.append(f"{r.figure:<28} {_g(r.a):>12} {_g(r.b):>12} {_g(r.ratio):>9}  {r.more_severe}")
    return "\n".join(lines) + "\n"


def to_json(a_name: str, b_name: str, rows: list[Row]) -> str:
    import json

    def num(x):
        return None if x is None or not math.isfinite(x) else x

    body = {
        "a": a_name,
        "b": b_name,
        "rows": [
            {
                "figure": r.figure,
                "unit": SEVERITY[r.figure][1],
                "direction": SEVERITY[r.figure][0],
                "a": num(r.a),
                "b": num(r.b),
                "ratio": num(r.ratio),
                "more_severe": r.more_severe,
            }
            for r in rows
        ],
    }
    return json.dumps(body, indent=2) + "\n"
