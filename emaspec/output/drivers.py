"""Drivers to JSON, YAML and text: the contract of ``emaspec drivers`` (README).

Values are SI (angles in rad); the text format adds display units (deg, mm, Hz) beside.
"""

from __future__ import annotations

import json
import math

from emaspec import __version__
from emaspec.analyses.dynamics import Driver, DynamicsResult
from emaspec.analyses.kinematics import KinematicsResult
from emaspec.analyses.pass_region import CRITERION
from emaspec.analyses.verification import VerificationResult


def _num(x: float | None) -> float | None:
    """JSON has no inf or nan: they become null."""
    return None if x is None or not math.isfinite(x) else float(x)


def _driver(d: Driver) -> dict:
    out = {
        "value": _num(d.value),
        "unit": d.unit,
        "governed_by": d.governed_by,
        "equation": d.equation,
        "candidates": [{"source": c.source, "value": _num(c.value)} for c in d.candidates],
    }
    if d.at_deflection is not None:
        out["at_deflection"] = _num(d.at_deflection)
    return out


def drivers_document(
    spec_file: str,
    result: DynamicsResult | None,
    verification: VerificationResult | None,
    kinematics: KinematicsResult | None = None,
    architecture=None,
    spec=None,
) -> dict:
    """The drivers of one spec as plain data (the JSON contract).

    With ``spec``, a driver governed by a band or a step, and each verification point, carries
    the document's identifier of it beside its 0-based path (``"requirement": "TVC-01-STEP-2"``).
    """
    drivers = {d.name: _driver(d) for d in result.drivers()} if result else {}
    for d in kinematics.drivers if kinematics else ():
        drivers[d.name] = _driver(d)
    doc: dict = {
        "spec": spec_file,
        "emaspec_version": __version__,
        "position_unit": result.position_unit if result else None,
        "drivers": drivers,
    }
    if kinematics is not None:
        doc["kinematics"] = {"mechanism": kinematics.kind, "output_unit": kinematics.unit}
    if architecture is not None:
        doc["architecture"] = architecture_document(architecture)
        drivers["peak_power"] = {
            "value": _num(architecture.peak_power),
            "unit": "W",
            "equation": "P_m = F_max V_max (paper 4.5.1)",
            "governed_by": f"{architecture.force.source} x {architecture.speed.source}",
        }
        if architecture.power_rate is not None:
            drivers["power_rate"] = {
                "value": _num(architecture.power_rate),
                "unit": "W/s",
                "equation": "P_r = A_max F_max (paper 4.5.1)",
                "governed_by": f"{architecture.acceleration.source} x {architecture.force.source}",
            }
    if result is not None and verification is not None and not verification.unresolved:
        model_limits(drivers, doc, verification, result.position_unit)
    if spec is not None:
        _identify(doc, spec)
    if result is not None and result.motor is not None:
        m = result.motor
        worst = min(m.margins, key=lambda x: min(x.current_linear, x.voltage_linear), default=None)
        doc["motor"] = {
            "output_per_motor_radian": _num(m.output_per_motor_radian),
            "acceleration_limit": _num(m.accel_limit),
            "speed_limit": _num(m.speed_limit),
            "required_acceleration_constant": _num(m.required_accel_constant),
            "required_speed_constant": _num(m.required_speed_constant),
            "worst_margin": None
            if worst is None
            else {
                "band": worst.band,
                "frequency": worst.omega / (2 * math.pi),
                "current_linear": _num(worst.current_linear),
                "current_nonlinear": _num(worst.current_nonlinear),
                "voltage_linear": _num(worst.voltage_linear),
                "voltage_nonlinear": _num(worst.voltage_nonlinear),
            },
            "note": m.note,
        }
    return doc


def _identify(doc: dict, spec) -> None:
    """``requirement`` beside each path of ``doc`` that names a band or a step (emaspec.spec.ids)."""
    from emaspec.spec.ids import ids_by_path, requirement_of
    from emaspec.spec.yamlsource import parse_path

    table = ids_by_path(spec)

    def of(path) -> str | None:
        return requirement_of(parse_path(path), table) if isinstance(path, str) and "[" in path else None

    for d in doc["drivers"].values():
        if of(d.get("governed_by")):
            d["requirement"] = of(d["governed_by"])
    limits = doc.get("model_limits") or {}
    for c in [*doc.get("verification", ()), *limits.get("checks", ())]:
        if of(c["path"]):
            c["requirement"] = of(c["path"])


def _check(c) -> dict:
    return {
        "path": c.path,
        "quantity": c.quantity,
        "frequency": _num(c.frequency),
        "simulated": _num(c.simulated),
        "limit": _num(c.limit),
        "bound": c.bound,
        "passed": c.passed,
        "method": c.method,
    }


def model_limits(drivers: dict, doc: dict, v: VerificationResult, unit: str) -> None:
    """The verified model limits as drivers, the checks at the paper's bounds, and the pass region."""
    pair, equation = v.limits, f"the saturated model's (paper fig 7) pass region over (V, A); {CRITERION}"
    note = linear_only_note(v, unit)
    missed = next((c.path for c in v.checks if not c.passed), "none")
    drivers["model_limit_factor"] = {
        "value": _num(pair.factor) if pair else None,
        "unit": "1",
        "governed_by": (
            pair.acceleration_bounded_by if pair.acceleration_factor >= pair.speed_factor else pair.speed_bounded_by
        )
        if pair
        else missed,
        "equation": equation,
    }
    for key, value, factor, by in (
        ("model_speed_limit", pair and pair.speed, pair and pair.speed_factor, pair and pair.speed_bounded_by),
        (
            "model_acceleration_limit",
            pair and pair.acceleration,
            pair and pair.acceleration_factor,
            pair and pair.acceleration_bounded_by,
        ),
    ):
        drivers[key] = {
            "value": _num(value),
            "unit": f"{unit}/s" if key == "model_speed_limit" else f"{unit}/s^2",
            "factor": _num(factor),
            "governed_by": by,
            "equation": equation,
        }
        if note:
            drivers[key]["note"] = note
    doc["verification"] = [_check(c) for c in v.checks]
    region = v.region
    doc["model_limits"] = {
        "criterion": CRITERION,
        "paper_missed": missed,
        "checks": [_check(c) for c in pair.checks] if pair else [],
        "linear_only": [
            {"path": x.path, "speed": _num(x.speed), "acceleration": _num(x.acceleration)} for x in v.linear_only
        ],
        "failing_unsaturated": [c.path for c in v.failing_unsaturated],
        "stated": None
        if v.stated is None
        else {
            "speed": _num(v.stated[0]),
            "acceleration": _num(v.stated[1]),
            "missed": next((c.path for c in v.stated_checks if not c.passed), None),
        },
        "note": note,
        "region": None
        if region is None
        else {
            "speed_factors": [_num(x) for x in region.speed_factors],
            "acceleration_factors": [_num(x) for x in region.acceleration_factors],
            "together": ["".join("1" if x else "0" for x in row) for row in region.together],
            "simulations": region.simulations + (pair.simulations + 1 if pair else 0),
        },
    }


def write_pass_region(report, path, allow_outside: bool | None = None) -> bool:
    """Draw a spec's pass region (emaspec.report.figures.pass_region) to ``path``; False without one.

    ``allow_outside``: as emaspec.fileio.write_atomic_bytes (a symlink out of the working tree).
    """
    from emaspec.analyses.dynamics_figures import pass_region_map
    from emaspec.analyses.verification import stated_limits
    from emaspec.fileio import write_atomic_bytes
    from emaspec.report.figures import pass_region

    spec = report.check.loaded.spec
    note = linear_only_note(report.verification, report.dynamics.position_unit) if report.verification else ""
    data = pass_region_map(report.verification, stated_limits(spec), note)
    if data is None:
        return False
    write_atomic_bytes(path, pass_region(data, report.dynamics.position_unit), allow_outside)
    return True


def linear_only_note(v: VerificationResult, unit: str) -> str:
    """One sentence where no pair of limits meets a step (empty otherwise)."""
    if not v.linear_only:
        return ""
    x = v.linear_only[0]
    return (
        f"No pair of speed and acceleration limits meets {x.path}: the saturated model meets it only where it "
        f"never saturates on that step (V >= {x.speed:.4g} {unit}/s, A >= {x.acceleration:.4g} {unit}/s^2)."
    )


def architecture_document(a) -> dict:
    """Technology selection (fig 18), inertia share and Van de Straete as plain data."""
    out = {
        "force": {"value": _num(a.force.value), "source": a.force.source},
        "speed": {"value": _num(a.speed.value), "source": a.speed.source},
        "acceleration": None
        if a.acceleration is None
        else {"value": _num(a.acceleration.value), "source": a.acceleration.source},
        "output_per_motor_revolution": _num(a.output_per_rev),
        "suitable_technology": a.suitable,
        "technologies": [
            {
                "name": t.name,
                "ratio_range": [_num(t.min_ratio), _num(t.max_ratio)],
                "feasible_ratios": None if t.feasible is None else [_num(x) for x in t.feasible],
                "lightest_motor": None
                if t.ratio is None
                else {
                    "ratio": _num(t.ratio),
                    "peak_torque": _num(t.motor_torque),
                    "max_speed": _num(t.motor_speed),
                    "mass": _num(t.motor_mass),
                    "rotor_inertia": _num(t.motor_inertia),
                },
            }
            for t in a.technologies
        ],
    }
    if a.inertia is not None:
        i = a.inertia
        out["inertia_share"] = {
            "value": _num(i.share),
            "ratio": _num(i.ratio),
            "ratio_source": i.ratio_source,
            "motor": i.motor_source,
            "peak_torque": _num(i.motor_torque),
            "inertial_torque": _num(i.inertial_torque),
        }
    if a.van_de_straete is not None:
        v = a.van_de_straete
        out["van_de_straete"] = {
            "feasible_ratios": None if v.ratio_range is None else [_num(x) for x in v.ratio_range],
            "n_star_range": None if v.n_star_range is None else [_num(x) for x in v.n_star_range],
            "least_torque_ratio": _num(v.best_ratio),
            "least_peak_torque": _num(v.best_torque),
            "points": v.points,
        }
    return out


def to_json(docs: list[dict]) -> str:
    body = docs[0] if len(docs) == 1 else docs
    return json.dumps(body, indent=2, ensure_ascii=False) + "\n"


def to_yaml(docs: list[dict]) -> str:
    import yaml

    body = docs[0] if len(docs) == 1 else docs
    return yaml.safe_dump(body, sort_keys=False, allow_unicode=True, width=100)


def _shown(value: float | None, unit: str) -> str:
    """SI value with a display unit beside: ``0.2327 rad/s (13.33 deg/s)``, ``0.056 m/s (56 mm/s)``."""
    if value is None:
        return "-"
    text = f"{value:.6g} {unit}"
    if unit.startswith("rad"):
        text += f" ({math.degrees(value):.4g} {unit.replace('rad', 'deg', 1)})"
    elif unit == "m" or unit.startswith("m/"):
        text += f" ({value * 1e3:.4g} m{unit})"
    return text


def to_text(docs: list[dict]) -> str:
    lines = []
    for doc in docs:
        if not doc["drivers"]:
            lines.append(f"{doc['spec']}: {doc['note']}")
            continue
        unit = doc["position_unit"] or doc.get("kinematics", {}).get("output_unit")
        lines.append(f"{doc['spec']}: drivers (positions in {unit})")
        for name, d in doc["drivers"].items():
            value, unit = d["value"], d["unit"]
            if name == "natural_frequency" and value is not None:
                shown = f"{value:.6g} rad/s ({value / (2 * math.pi):.4g} Hz)"
            elif unit == "1":
                shown = "-" if value is None else f"{value:.6g}"
            else:
                shown = _shown(value, unit)
            by = f"  governed by {d['governed_by']}" if d.get("governed_by") else ""
            by += f" ({d['requirement']})" if d.get("requirement") else ""
            if d.get("at_deflection") is not None:
                by += f" at {math.degrees(d['at_deflection']):.4g} deg"
            lines.append(f"  {name:<26} {shown:<34}{by}")
        checks = doc.get("verification", [])
        if checks:
            failed = [c for c in checks if not c["passed"]]
            lines.append(f"  verification: {len(checks)} simulated points, {len(failed)} missed at the paper's bounds")
            for c in failed:
                said = f"{c['path']} ({c['requirement']})" if c.get("requirement") else c["path"]
                lines.append(f"    missed {said}: {c['simulated']:.5g} against {c['limit']:.5g} ({c['bound']})")
        limits = doc.get("model_limits")
        if limits:
            if limits["note"]:
                lines.append(f"  model limits: {limits['note']}")
            elif limits["checks"]:
                met = sum(c["passed"] for c in limits["checks"])
                lines.append(
                    f"  model limits ({limits['criterion']}): {met} of {len(limits['checks'])} points met there; "
                    f"{limits['region']['simulations']} pairs simulated"
                )
        arch = doc.get("architecture")
        if arch:
            best = next((t for t in arch["technologies"] if t["name"] == arch["suitable_technology"]), None)
            if best:
                m = best["lightest_motor"]
                lines.append(
                    f"  technology: {best['name']} (ratios {_g(best['feasible_ratios'][0])}-"
                    f"{_g(best['feasible_ratios'][1])}); lightest motor {_g(m['peak_torque'])} N*m, "
                    f"{_g(m['max_speed'] * 30 / math.pi)} rpm, {_g(m['mass'])} kg at ratio {_g(m['ratio'])}"
                )
            else:
                lines.append("  technology: none of the table meets the figures")
            if "inertia_share" in arch:
                i = arch["inertia_share"]
                lines.append(
                    f"  inertia: {100 * i['value']:.2f} % of the {i['motor']}'s peak torque at ratio {_g(i['ratio'])}"
                )
            v = arch.get("van_de_straete")
            if v and v["feasible_ratios"]:
                lines.append(
                    f"  van de Straete: the spec motor works at ratios {_g(v['feasible_ratios'][0])}-"
                    f"{_g(v['feasible_ratios'][1])}, least torque at {_g(v['least_torque_ratio'])}"
                )
        motor = doc.get("motor")
        if motor and motor["worst_margin"]:
            w = motor["worst_margin"]
            worst = min(w["current_linear"], w["voltage_linear"])
            lines.append(
                f"  motor: at the output {_g(motor['acceleration_limit'])} {doc['position_unit']}/s^2 "
                f"(eq 2) and {_g(motor['speed_limit'])} {doc['position_unit']}/s (eq 3); "
                f"least margin {100 * worst:+.0f} % at {w['frequency']:.3g} Hz"
            )
        elif motor:
            lines.append(
                f"  motor: needs K_m*I_max/J >= {_g(motor['required_acceleration_constant'])} rad/s^2 and "
                f"U_max/K_m >= {_g(motor['required_speed_constant'])} rad/s at the motor"
                + (f"; {motor['note']}" if motor["note"] else "")
            )
    return "\n".join(lines) + "\n"


def _g(x: float | None) -> str:
    return "-" if x is None else f"{x:.4g}"
