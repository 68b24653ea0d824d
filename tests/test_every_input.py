"""Every input the format accepts changes some output, or is on the documented list of informative fields.

The walk (issue 10, "test of the whole"): every leaf of the shipped aileron spec, plus
every field the model allows there that the aileron does not set (ADDITIONS: each with a
valid value; fields that exclude one another replace their alternative), is changed
within its valid range, and some output must change: the findings of ``check``, the
``drivers`` document, then (only when those did not change, they are dearer) the findings
of ``check --deep``, the reduced document and the requirements document (its model as
JSON). The rotary mechanisms, which a linear actuator refuses (EMA-KIN-001), are walked on
a small rotary spec. A field of the model that is neither walked nor listed fails the
suite: a new field must be read by something, or be declared informative here and in
the README ("Informative fields").

Outputs are compared with their locations taken out (a changed value can move lines) and
without the spec's own digest. Cost: 211 variants; the cheap outputs decide about half of
them; the dear analyses (verification, architecture, profiles' pass, reduction) are shared
across variants that leave their inputs alone (shared_dear_analyses) and within a variant
through the check's context. About 90 s of CPU on this 2-core machine (measured with
/usr/bin/time while other work shared it: 91 s user, 3 min 50 s wall).
"""

from __future__ import annotations

import copy
import datetime
import functools
import gzip
import json
import re
import shutil
import types
import typing
from pathlib import Path

import pytest
import yaml
from pydantic import BaseModel

from emaspec.checks.loading import load_spec
from emaspec.runner import CheckOptions, DriversReport, check_file
from emaspec.spec.model import Spec
from tests.conftest import SPECS

# Fields that change no output by design: free text a reader sees in the spec only.
# The same list is in README.md ("Informative fields"); test_readme_lists_the_informative_fields.
INFORMATIVE = {
    ("mission", "profiles", "*", "description"): "free text about the record, for the spec's reader",
    ("motor", "mass"): "the candidate motor's datasheet mass: the method sizes motors by the scaling laws of "
    "architecture.reference_motor (paper 4.5), which a given motor's mass does not enter",
}

# Fields with a single valid value, which cannot change within their range.
SINGLE_VALUED = {("emaspec",): "the format version: this emaspec reads version 1 only"}


class _OnSpec:
    """An addition made on the whole spec's data (its section may be absent): ``fn(data)``."""

    def __init__(self, fn) -> None:
        self.fn = fn


def _ref0(data) -> dict:
    return data["mission"]["profiles"][0]


def _eq(data) -> dict:
    return data["mission"].setdefault("equivalents", {})


# Fields the aileron does not set: a valid value each, and the keys it replaces (alternatives).
ADDITIONS: dict[tuple, tuple[object, tuple[tuple, ...]]] = {
    # the component drivers of paper section 2 (emaspec.analyses.components): defaults the aileron keeps
    ("screw", "youngs_modulus"): ("200 GPa", ()),
    ("screw", "density"): ("7800 kg/m^3", ()),
    ("screw", "speed_factor"): ("70 %", ()),
    ("rod_end", "transient_swing"): ("30 deg", ()),
    ("rod_end", "ambient_temperature"): ("60 degC", ()),
    ("housing", "max_damage"): (0.5, ()),
    ("power_electronics", "bus_voltage"): ("300 V", ()),
    ("power_electronics", "min_frequency_ratio"): (15, ()),
    ("power_electronics", "coolant_temperature"): ("90 degC", ()),
    ("power_electronics", "heating_time"): ("3 s", ()),
    ("power_electronics", "lifetime_model"): ("LESIT", ()),
    ("power_electronics", "max_damage"): (0.5, ()),
    ("ignore",): (["EMA-ARC-003"], ()),
    ("dynamics", "damping"): (0.8, ()),
    ("dynamics", "harmonic", "bands", "*", "phase", "max"): ("10 deg", ()),
    ("dynamics", "verification", "sample_rate"): ("20 kHz", ()),
    ("dynamics", "verification", "lowest_frequency"): ("0.2 Hz", ()),
    ("dynamics", "verification", "points_per_band"): (7, ()),
    ("limits", "hinge", "stall_load"): ("2.5 kN*m", ()),
    ("transmission", "preload"): ("2 kN", ()),
    ("motor", "max_winding_temperature"): ("140 degC", (("motor", "insulation_class"),)),
    ("thermal", "time_constant"): ("20 min", ()),
    ("thermal", "rest_time"): ("30 min", (("thermal", "rest_share"),)),
    ("thermal", "start"): ("cold", ()),
    ("endurance", "life_hours"): ("100000 h", ()),
    # a threshold: above the aileron's least transmission angle (60.2 deg), so that the warning comes
    ("kinematics", "min_transmission_angle"): ("65 deg", ()),
    ("kinematics", "simplified_tolerance"): ("1 %", ()),
    ("mission", "profiles", "*", "resample"): ("0.2 s", ()),
    # the time base: each is stated in the reduced document's provenance.reading
    ("mission", "profiles", "*", "jitter"): ("5 %", ()),
    ("mission", "profiles", "*", "duplicates"): ("error", ()),
    ("mission", "profiles", "*", "max_gap"): (lambda ref: ref.update({"resample": "0.1 s", "max_gap": "1 s"}), ()),
    # a channel on a clock of its own (here every row a sample of it): the clocks are listed
    **{("mission", "profiles", "*", "multirate", role): ("t", ()) for role in ("position", "load", "q", "alpha")},
    ("mission", "profiles", "*", "multirate", "phase"): ("t", ()),
    # the flight in two segment files (split in _scratch): the provenance names them
    ("mission", "profiles", "*", "segments"): (
        ["profiles/part-1.csv.gz", "profiles/part-2.csv.gz"],
        (("mission", "profiles", 0, "file"),),
    ),
    # a drop-exact tolerance (the aileron has no repeated time): stated in provenance.reading
    **{
        ("mission", "profiles", "*", "duplicate_tolerance", role): (
            _OnSpec(lambda d, role=role, value=value: _ref0(d).update({"duplicate_tolerance": {role: value}})),
            (),
        )
        for role, value in (("relative", 1e-9), ("position", 1e-9), ("load", 1e-6), ("q", 1e-6), ("alpha", 1e-9))
    },
    # the load-spectrum figures and the rainflow bins (issue 23)
    **{
        ("mission", "equivalents", "rainflow", what, key): (
            _OnSpec(lambda d, what=what, key=key, v=v: _eq(d).setdefault("rainflow", {}).update({what: {key: v}})),
            (),
        )
        for what, key, v in [
            ("load", "bins", 64),
            ("load", "width", "100 N"),
            ("stroke", "bins", 16),
            ("stroke", "width", "0.5 mm"),
        ]
    },
    **{
        ("mission", "equivalents", "equivalent_loads", "*", key): (
            _OnSpec(lambda d: _eq(d).update({"equivalent_loads": [{"exponent": 4, "cycles": 10_000_000}]})),
            (),
        )
        for key in ("exponent", "cycles")
    },
    **{
        ("mission", "equivalents", "sn_curve", key): (
            _OnSpec(
                lambda d: _eq(d).update(
                    {"sn_curve": {"exponent": 4, "knee_range": "2 kN", "knee_cycles": 2_000_000, "exponent_below": 7}}
                )
            ),
            (),
        )
        for key in ("exponent", "knee_range", "knee_cycles", "exponent_below")
    },
    ("mission", "equivalents", "step_duration"): ("30 min", ()),
    ("mission", "equivalents", "time_interval"): ("120 s", ()),
    ("mission", "equivalents", "stroke_bins"): (50, ()),
    ("mission", "load_tolerance"): ("1 %", ()),
    ("mission", "equivalents", "thermal_model"): ("envelope", ()),
    ("mission", "equivalents", "sine_id"): ("AIL-01-FATIGUE", ()),
    ("mission", "equivalents", "step_id"): ("AIL-01-STALL", ()),
    ("document", "title"): ("Aileron EMA requirements", ()),
    ("document", "scope"): ("For the supplier consultation of the outboard aileron.", ()),
    # the pass region as the joint normative speed and acceleration requirement (issue 20 item 1)
    ("document", "requirements"): ("pass-region", ()),
    ("power_electronics", "coffin_manson_coefficient"): (_OnSpec(lambda data: _coffin_manson(data)), ()),
    ("power_electronics", "coffin_manson_exponent"): (_OnSpec(lambda data: _coffin_manson(data, exponent=4)), ()),
    ("architecture", "screw_pitch"): ("4 mm", ()),
    ("architecture", "inertia_threshold"): ("0.5 %", ()),
}

# Where a generic change is not a meaningful one, the variant is built by hand.
OVERRIDES: dict[tuple, typing.Callable[[dict], None]] = {}


def _override(path):
    def register(fn):
        OVERRIDES[path] = fn
        return fn

    return register


@_override(("dynamics", "at"))
def _at_hinge(data):
    # the same requirements written at the hinge (angles: 80 mm arm, 0.1 mm is 0.072 deg)
    d = data["dynamics"]
    d["at"] = "hinge"
    d["harmonic"]["amplitude"] = "0.07 deg"
    d["steps"] = [
        {"from": "0 deg", "to": "0.4 deg", "response_time": "0.2 s", "overshoot": "5 %"},
        {"from": "-10 deg", "to": "10 deg", "response_time": "1.6 s", "overshoot": "2 %"},
    ]


@_override(("actuator", "motion"))
def _rotary(data):
    # a rotary actuator needs a rotary mechanism and rotary limits: a whole other spec (ROTARY walks it)
    data["actuator"]["motion"] = "rotary"
    for section in ("kinematics", "transmission", "mission"):
        data.pop(section)
    data["limits"].pop("actuator")
    _at_hinge(data)


@_override(("power_electronics", "foster_resistances"))
def _foster_resistances(data):
    # the module's network twice as resistive: the junction swings twice as far
    data["power_electronics"]["foster_resistances"] = ["0.1 K/W", "0.5 K/W", "0.8 K/W"]


@_override(("power_electronics", "foster_time_constants"))
def _foster_time_constants(data):
    # a slower last cell: less of its resistance is reached at the heating time
    data["power_electronics"]["foster_time_constants"] = ["2 ms", "50 ms", "2 s"]


def _coffin_manson(data, exponent=5):
    # the module's life by Coffin-Manson, N_f = A dT_j^-n, in place of CIPS 2008 (both fields go together)
    pe = data["power_electronics"]
    pe.update({"lifetime_model": "CoffinManson", "coffin_manson_coefficient": 1e9, "coffin_manson_exponent": exponent})


@_override(("thermal", "model"))
def _one_body(data):
    data["thermal"]["model"] = "one_body"
    for key in ("k_R", "k_C"):
        data["thermal"].pop(key)


@_override(("mission", "profiles", "*", "file"))
def _other_file(data):
    data["mission"]["profiles"][0]["file"] = "profiles/other.csv.gz"


@_override(("mission", "profiles", "*", "at"))
def _at_actuator(data):
    # a record at the actuator: the rod position and force columns (here the same columns, in mm and N)
    ref = data["mission"]["profiles"][0]
    ref["at"] = "actuator"
    ref["units"] = {"time": "s", "position": "mm", "load": "N"}
    ref["columns"] = {"time": "t", "position": "beta", "load": "moment"}


def _in_segments(ref: dict) -> None:
    ref.pop("file")
    ref["files"] = [{"segments": ["profiles/part-1.csv.gz", "profiles/part-2.csv.gz"], "count": ref.pop("count")}]


# Fields that exclude fields the aileron sets: walked on a variant of the aileron that uses them.
ALTERNATIVES = {
    "aileron-fleet": (
        ("mission", ("profiles",)),
        # the same flight named as a fleet of one file with its own count (issue 12)
        lambda d: d["mission"]["profiles"][0].update(
            {
                "files": [
                    {"file": d["mission"]["profiles"][0].pop("file"), "count": d["mission"]["profiles"][0].pop("count")}
                ]
            }
        ),
    ),
    "aileron-segments": (
        ("mission", ("profiles",)),
        # the flight as a fleet of one, recorded in two segment files (split in _scratch)
        lambda d: _in_segments(d["mission"]["profiles"][0]),
    ),
    "aileron-rc": (
        ("thermal", ("R1", "R2", "C1", "C2")),
        # the same tau = (R1 + R2)(C1 + C2) = 15 min and R_th = 2.5 K/W as the aileron's
        lambda d: (
            d["thermal"].update({"R1": "1 K/W", "R2": "1.5 K/W", "C1": "120 J/K", "C2": "240 J/K"})
            or [d["thermal"].pop(k) for k in ("time_constant", "k_R", "k_C", "resistance")]
        ),
    ),
    "aileron-arch": (
        ("architecture", ("reducers", "reference_motor")),
        # a technology table and a reference motor of the spec's own
        lambda d: d.update(
            {
                "architecture": {
                    "reducers": [
                        {"name": "spur", "min_ratio": 2, "max_ratio": 25},
                        {"name": "planetary", "max_ratio": 100},
                    ],
                    "reference_motor": {
                        "peak_torque": "2 N*m",
                        "rotor_inertia": "1e-5 kg*m^2",
                        "max_speed": "12000 rpm",
                        "mass": "1.5 kg",
                    },
                }
            }
        ),
    ),
    "aileron-revision": (
        ("document", ("revision", "date")),
        # a revision and date stated without a history (with one, they default to its last entry)
        lambda d: (
            d["document"].pop("revisions")
            and d["document"].update({"revision": "B", "date": datetime.date(2026, 6, 15)})
        ),
    ),
    "aileron-paper": (
        ("kinematics", ("three_bar",)),
        # the aileron's 3-bar by the paper's L_i and beta_i (mirrored: the paper's beta turns the other way)
        lambda d: (
            d["kinematics"].update(
                {
                    "three_bar": {
                        "hinge_range": ["-20 deg", "25 deg"],
                        "arm": "80 mm",
                        "initial_length": "352.278 mm",
                        "initial_angle": "83.4802 deg",
                    }
                }
            )
            or d["limits"]["hinge"].update({"travel": ["-20 deg", "20 deg"]})
        ),
    ),
}

# A rotary companion for the rotary mechanisms (refused on the linear aileron).
ROTARY = """\
emaspec: 1
actuator: {id: R-01, name: Rotary aileron, motion: rotary}
limits:
  hinge: {max_load: 1.9 kN*m, max_speed: 45 deg/s, max_acceleration: 40 deg/s^2, travel: [-25 deg, 20 deg]}
kinematics:
  four_bar: {hinge_range: [-25 deg, 20 deg], crank: 60 mm, coupler: 200 mm, rocker: 80 mm, ground: 205 mm,
             crank_angle: 90 deg, branch: open}
"""
ROTARY_FIXED = """\
emaspec: 1
actuator: {id: R-02, name: Direct drive, motion: rotary}
limits:
  hinge: {max_load: 1.9 kN*m, max_speed: 45 deg/s, travel: [-25 deg, 20 deg]}
kinematics:
  fixed_ratio: {ratio: 3, hinge_range: [-25 deg, 20 deg]}
"""


# ---- the model's fields ----------------------------------------------------------------------


def _unwrap(annotation):
    """(kind, inner): kind is model, list, tuple or leaf."""
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if origin is typing.Annotated:
        return _unwrap(args[0])
    if origin in (typing.Union, types.UnionType):
        inner = [a for a in args if a is not type(None)]
        return _unwrap(inner[0]) if len(inner) == 1 else ("leaf", annotation)
    if origin is list:
        return "list", args[0]
    if origin is tuple:
        return "tuple", args
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return "model", annotation
    return "leaf", annotation


def model_leaves(model=Spec, prefix=()) -> dict[tuple, object]:
    """Every leaf field of the format: path (list items as "*") -> its annotation."""
    out = {}
    for name, f in model.model_fields.items():
        out.update(_leaves(f.annotation, (*prefix, f.alias or name)))
    return out


def _leaves(annotation, path) -> dict[tuple, object]:
    kind, inner = _unwrap(annotation)
    if kind == "model":
        return model_leaves(inner, path)
    if kind == "list":
        sub_kind, _ = _unwrap(inner)
        return _leaves(inner, (*path, "*")) if sub_kind != "leaf" else {path: annotation}
    if kind == "tuple":
        out = {}
        for i, a in enumerate(inner):
            out.update(_leaves(a, (*path, i)))
        return out
    return {path: annotation}


def generic(path: tuple) -> tuple:
    """A data path with its list indices as "*" (fixed tuple positions, as travel's, stay).

    A list given its one item alone (``prepared_by: {name: ...}``) reads as item "*"; an
    identifiable value written ``{value: ..., id: ...}`` keeps its "value" or "id" last.
    """
    out, annotation = [], Spec
    for p in path:
        kind, inner = _unwrap(annotation)
        if kind == "list" and isinstance(p, str):  # the one item, given alone
            out.append("*")
            annotation = inner
            kind, inner = _unwrap(annotation)
        if kind == "model":
            annotation = next(f.annotation for n, f in inner.model_fields.items() if (f.alias or n) == p)
            out.append(p)
        elif kind == "list":
            annotation = inner
            out.append("*")
        elif kind == "tuple":
            annotation = inner[p]
            out.append(p)
        else:
            out.append(p)
    return tuple(out)


def field_of(gpath: tuple) -> tuple:
    """The model's field of a generic data path (an identifiable value's "value" and "id" are its field's)."""
    return gpath[:-1] if gpath and gpath[-1] in ("value", "id") and gpath[:-1] in model_leaves() else gpath


def data_leaves(data, path=(), annotation=Spec) -> list[tuple]:
    """Every leaf of a spec's data, guided by the model (a travel's two ends are two leaves, ignore one)."""
    kind, inner = _unwrap(annotation)
    if kind == "model" and isinstance(data, dict):
        fields = {(f.alias or n): f.annotation for n, f in inner.model_fields.items()}
        return [p for k, v in data.items() for p in data_leaves(v, (*path, k), fields[k])]
    if kind == "list" and isinstance(data, list) and _unwrap(inner)[0] != "leaf":
        return [p for i, v in enumerate(data) for p in data_leaves(v, (*path, i), inner)]
    if kind == "list" and isinstance(data, dict):  # a list given its one item alone
        return data_leaves(data, path, inner)
    if kind == "leaf" and isinstance(data, dict) and "value" in data:  # {value: ..., id: ...}
        return [(*path, key) for key in data]
    if kind == "tuple" and isinstance(data, list):
        return [p for i, v in enumerate(data) for p in data_leaves(v, (*path, i), inner[i])]
    return [path]


# ---- changing a value ------------------------------------------------------------------------


_NUMBER = re.compile(r"^\s*([-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*)$")


def candidates(value, annotation) -> list:
    """Changed values to try, in order, until one validates."""
    if isinstance(value, bool):
        return [not value]
    if isinstance(value, datetime.date):
        return [value + datetime.timedelta(days=1)]
    choices = _literal(annotation)
    if choices:
        return [c for c in choices if c != value]
    if isinstance(value, int):
        return [value + max(1, abs(value) // 4), max(1, value - max(1, abs(value) // 4))]
    if isinstance(value, float):
        return [value * 1.25 if value else 0.1, value * 0.8]
    if isinstance(value, str):
        m = _NUMBER.match(value)
        if m:
            x, unit = float(m.group(1)), m.group(2)
            if x == 0:
                return [f"{s} {unit}".strip() for s in ("1", "-1", "0.1")]
            return [f"{x * f:.6g} {unit}".strip() for f in (1.25, 0.8, 0.5, 2.0)]
        return [value + "x"]
    if isinstance(value, list):
        return [[*value, value[-1]]]
    raise AssertionError(f"no change for {value!r}")


def _literal(annotation) -> tuple:
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if origin is typing.Literal:
        return args
    for a in args:
        found = _literal(a)
        if found:
            return found
    return ()


def _get(data, path):
    for p in path:
        data = data[p]
    return data


def _set(data, path, value):
    for p in path[:-1]:
        data = data.setdefault(p, {}) if isinstance(data, dict) else data[p]
    data[path[-1]] = value


def _pop(data, path):
    try:
        parent = _get(data, path[:-1])
    except (KeyError, IndexError):
        return
    parent.pop(path[-1], None)


# ---- shared caches of the dear analyses ------------------------------------------------------------
#
# Each dear analysis is computed once for the inputs it reads, keyed by those inputs: the
# time-domain verification reads spec.dynamics only (emaspec.analyses.verification); the
# architecture (its continuous optimum) the sections named in cached_architecture; the
# profiles' pass of check --deep the mission, load, limits and actuator sections; the
# reduction every section but the load model when no profile recomputes the load
# (adapt.load_model), the document control, the suppressions and the actuator's name and
# description (and the spec file's digest, which the comparison leaves out).


@pytest.fixture(autouse=True, scope="module")
def shared_dear_analyses():
    import emaspec.analyses.architecture as architecture
    import emaspec.analyses.profiles as profiles
    import emaspec.analyses.verification as verification
    import emaspec.reduction as reduction

    verify, reduce, read = verification.verify_dynamics, reduction.reduce_spec, profiles.check_profiles
    verified, reduced, read_through = {}, {}, {}

    def cached_read(spec, folder, *args, **kwargs):
        # the profiles' pass reads the mission, the load model, the limits and the actuator's motion
        key = (spec.model_dump_json(include={"mission", "load", "limits", "actuator"}), str(folder), args)
        if key not in read_through:
            read_through[key] = read(spec, folder, *args, **kwargs)
        return read_through[key]

    def cached_verify(spec, result):
        key = spec.dynamics.model_dump_json()
        if key not in verified:
            verified[key] = verify(spec, result)
        return verified[key]

    def cached_reduce(spec, spec_file, dynamics=None, *args, **kwargs):
        load_used = spec.mission and any(p.adapt.load_model for p in spec.mission.profiles)
        exclude = {"actuator": {"name", "description"}, "document": True, "ignore": True}
        exclude |= {} if load_used else {"load": True}
        key = (spec.model_dump_json(exclude=exclude), args, tuple(sorted(kwargs.items())))
        if key not in reduced:
            reduced[key] = reduce(spec, spec_file, dynamics, *args, **kwargs)
        return reduced[key]

    def cached_architecture(spec, dynamics=None, kinematics=None, points=None):
        # the architecture reads the actuator's motion, the limits, the dynamics (at the actuator),
        # the kinematics, the transmission, the motor and its own section
        if points is not None:
            return architect(spec, dynamics, kinematics, points)
        include = {"actuator", "limits", "dynamics", "kinematics", "transmission", "motor", "architecture"}
        key = spec.model_dump_json(include=include)
        if key not in architected:
            architected[key] = architect(spec, dynamics, kinematics)
        return architected[key]

    architect, architected = architecture.analyse_architecture, {}
    verification.verify_dynamics, reduction.reduce_spec = cached_verify, cached_reduce
    profiles.check_profiles, architecture.analyse_architecture = cached_read, cached_architecture
    yield
    verification.verify_dynamics, reduction.reduce_spec, profiles.check_profiles = verify, reduce, read
    architecture.analyse_architecture = architect


# ---- the outputs -----------------------------------------------------------------------------

_WHERE = re.compile(r"[^\s(),]*\.yaml:\d+(:\d+)?")


def _clean(x):
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items() if k not in ("sha256", "spec_sha256", "line", "spec_line")}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    if isinstance(x, str):
        return _WHERE.sub("<where>", x)
    return x


def _findings(report) -> str:
    return json.dumps(
        _clean([[f.code, f.level, f.message, f.value, f.limit, f.unit] for f in report.findings]), sort_keys=True
    )


@functools.cache
def _scratch() -> Path:
    import tempfile

    folder = Path(tempfile.mkdtemp(prefix="emaspec-every-input-"))
    shutil.copytree(SPECS / "profiles", folder / "profiles")
    # the same record under another name, for the variant that changes profiles[].file
    shutil.copy(folder / "profiles" / "aileron-flight.csv.gz", folder / "profiles" / "other.csv.gz")
    # ... and in two segments, the header in each, for the variants with segments
    lines = gzip.decompress((folder / "profiles" / "aileron-flight.csv.gz").read_bytes()).splitlines(keepends=True)
    half = len(lines) // 2
    for name, rows in (("part-1", lines[1:half]), ("part-2", lines[half:])):
        (folder / "profiles" / f"{name}.csv.gz").write_bytes(gzip.compress(b"".join([lines[0], *rows]), mtime=0))
    return folder


def cheap(path: Path) -> tuple[str, ...]:
    """check's findings and the drivers document without the time-domain verification."""
    from emaspec.output.drivers import drivers_document

    report = check_file(path, CheckOptions(use_config=False))
    ctx = report.context
    drivers = ""
    if ctx is not None and not any(f.level == "error" for f in report.findings):
        drivers = json.dumps(
            _clean(drivers_document(path.name, ctx.dynamics(), None, ctx.kinematics(), ctx.architecture())),
            sort_keys=True,
            default=str,
        )
    return _findings(report), drivers


def dear(path: Path):
    """check --deep's findings, the drivers with their verification, the reduced document and the
    requirements document, one after the other (a generator: the comparison stops at the first that
    differs); one reduction and one verification shared through the check's context."""
    from emaspec import reduced as out
    from emaspec.output.drivers import drivers_document
    from emaspec.report.build import build_document
    from emaspec.report.render import document_json

    report = check_file(path, CheckOptions(use_config=False, deep=True))
    yield _findings(report)
    ctx = report.context
    if ctx is None or any(f.level == "error" for f in report.findings):
        return
    verified = drivers_document(path.name, ctx.dynamics(), ctx.verification(), ctx.kinematics(), ctx.architecture())
    yield json.dumps(_clean(verified), sort_keys=True, default=str)
    reduced = ctx.reduction()
    yield json.dumps(_clean(out.as_data(reduced)), sort_keys=True) if reduced else ""
    drivers = DriversReport(report, ctx.dynamics(), ctx.verification(), ctx.kinematics(), ctx.architecture())
    document = build_document(ctx.spec, report.loaded.source, path.name, "", drivers, reduced, figures=False)
    yield json.dumps(_clean(json.loads(document_json(document))), sort_keys=True)


def _write(data: dict, name: str) -> Path:
    """``data`` as ``<scratch>/<name>/spec.yaml``: every spec of the walk has the same file name (outputs name it)."""
    folder = _scratch() / name
    folder.mkdir(exist_ok=True)
    if not (folder / "profiles").exists():
        shutil.copytree(_scratch() / "profiles", folder / "profiles")
    path = folder / "spec.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False, allow_unicode=True), encoding="utf-8")
    return path


class Base:
    """A base spec, its outputs computed once."""

    def __init__(self, text: str | dict, name: str) -> None:
        self.data = yaml.safe_load(text) if isinstance(text, str) else text
        self.name = name
        self.path = _write(self.data, name)
        self._cheap = self._dear = None

    def cheap(self):
        if self._cheap is None:
            self._cheap = cheap(self.path)
        return self._cheap

    def dear(self):
        if self._dear is None:
            self._dear = tuple(dear(self.path))
        return self._dear


@functools.cache
def aileron() -> Base:
    return Base((SPECS / "aileron.yaml").read_text(encoding="utf-8"), "aileron")


@functools.cache
def base_named(name: str) -> Base:
    if name == "aileron":
        return aileron()
    if name in ALTERNATIVES:
        data = copy.deepcopy(aileron().data)
        ALTERNATIVES[name][1](data)
        return Base(data, name)
    return Base(ROTARY if name == "four_bar" else ROTARY_FIXED, name)


def variant(base: Base, path: tuple, change) -> Path | None:
    """The first valid variant of ``base`` with ``change`` applied, written out; None when none validates."""
    for attempt in change:
        data = copy.deepcopy(base.data)
        attempt(data)
        p = _write(data, "variant")
        if load_spec(p).spec is not None:
            return p
    return None


def changes_something(base: Base, path: tuple, change) -> tuple[bool, str]:
    p = variant(base, path, change)
    assert p is not None, f"{path}: no valid change (see candidates, or add an override)"
    got = cheap(p)
    if got != base.cheap():
        return True, "cheap"
    theirs = base.dear()
    i = -1
    for i, ours in enumerate(dear(p)):
        if i >= len(theirs) or ours != theirs[i]:
            return True, "dear"
    return i + 1 != len(theirs), "dear"


def _changes_for(base: Base, path: tuple, annotation):
    gpath = generic(path)
    if gpath in OVERRIDES:
        return [OVERRIDES[gpath]]
    value = _get(base.data, path)
    return [(lambda data, v=v: _set(data, path, v)) for v in candidates(value, annotation)]


def _additions_for(base: Base, gpath: tuple):
    value, replaces = ADDITIONS[gpath]
    concrete = tuple(0 if p == "*" else p for p in gpath)

    def add(data):
        for r in replaces:
            _pop(data, r)
        if isinstance(value, _OnSpec):
            value.fn(data)
        elif callable(value):  # fields that go together: set on the item they belong to
            value(_get(data, concrete[:-1]))
        else:
            _set(data, concrete, copy.deepcopy(value))

    return [add]


def walk_items() -> list[tuple[str, tuple]]:
    """(base name, data path or generic path) of every variant of the walk."""
    fields = model_leaves()
    base = aileron()
    items = []
    seen = set()
    for path in data_leaves(base.data):
        gpath = field_of(generic(path))
        if gpath in SINGLE_VALUED or gpath in INFORMATIVE:
            seen.add(gpath)
            continue
        items.append(("aileron", path))
        seen.add(gpath)
    for gpath in ADDITIONS:
        items.append(("aileron+", gpath))
        seen.add(gpath)
    walks = [(name, (section, keys)) for name, ((section, keys), _) in ALTERNATIVES.items()]
    walks += [("four_bar", ("kinematics", ("four_bar",))), ("fixed_ratio", ("kinematics", ("fixed_ratio",)))]
    for name, (section, keys) in walks:
        for path in data_leaves(base_named(name).data):
            if path[0] == section and path[1] in keys:
                items.append((name, path))
                seen.add(field_of(generic(path)))
    missing = [p for p in fields if p not in seen and p not in INFORMATIVE]
    return items, missing


def test_the_outputs_compared_are_deterministic():
    # the control: the base written again gives the same outputs, so a difference is the change's
    base = aileron()
    again = _write(copy.deepcopy(base.data), "variant")
    assert cheap(again) == base.cheap()
    assert tuple(dear(again)) == base.dear()
    assert len(base.dear()) == 4 and all(base.dear()) and all(base.cheap())
    assert '"error"' not in base.cheap()[0] and '"error"' not in base.dear()[0]


def test_readme_lists_the_informative_fields():
    from tests.conftest import ROOT

    text = (ROOT / "README.md").read_text(encoding="utf-8")
    start = text.index("**Informative fields.**")
    paragraph = text[start : text.index("\n\n", start)]
    for path in INFORMATIVE:
        assert f"`{'.'.join(path).replace('.*', '[]')}`" in paragraph, path


def test_every_field_of_the_model_is_walked():
    _, missing = walk_items()
    assert not missing, f"fields neither walked nor informative: {missing}"


def _annotation(gpath):
    return model_leaves().get(field_of(gpath))


@pytest.mark.parametrize(
    "base_name, path", walk_items()[0], ids=lambda x: ".".join(map(str, x)) if isinstance(x, tuple) else x
)
def test_changing_the_input_changes_an_output(base_name, path):
    if base_name == "aileron+":
        base = aileron()
        change = _additions_for(base, path)
    else:
        base = base_named(base_name)
        change = _changes_for(base, path, _annotation(generic(path)))
    changed, _ = changes_something(base, path, change)
    assert changed, f"{'.'.join(map(str, path))}: no output of check, drivers, check --deep, reduce or render changed"
