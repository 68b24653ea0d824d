"""An ActuatorModel as an FMI 2.0 FMU: Co-Simulation and Model Exchange in one archive.

The C source and modelDescription.xml come from the jinja2 templates under
templates/fmu/; the archive is the FMI source-code layout (``sources/``) plus, where a C
compiler is found, ``binaries/linux64`` (or the platform's folder). The FMI 2.0 headers
are not shipped: the compile takes them from the installed fmpy (``fmpy/c-code``), and a
receiver builds with its own tool's. Deterministic: entries sorted, fixed timestamps and
modes, so the same spec gives the same bytes (the binary is the compiler's: gcc gives the
same bytes for the same source and flags, measured; another compiler may not).
"""

from __future__ import annotations

import io
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import zipfile
from dataclasses import dataclass
from pathlib import Path

import jinja2

from emaspec import __version__
from emaspec.errors import UsageError
from emaspec.model.actuator import ActuatorModel

ZIP_DATE = (1980, 1, 1, 0, 0, 0)  # the earliest a zip holds: a fixed timestamp, for the same bytes
CFLAGS = ("-shared", "-fPIC", "-O2", "-ffp-contract=off", "-g0")
COMPILERS = ("cc", "gcc", "clang")


@dataclass
class Var:
    """One scalar variable of the FMU. unit: a UnitDefinitions name or ""; start None where it has none."""

    name: str
    causality: str
    variability: str
    unit: str
    description: str
    start: float | int | None = None
    initial: str = ""
    type: str = "Real"
    vr: int = 0
    index: int = 0
    derivative: int = 0
    key: str = ""  # the C template's name of its value reference
    max: int = 0

    @property
    def macro(self) -> str:
        return "VR_" + self.key.upper()

    @property
    def xml_start(self) -> str:
        return _xml_number(self.start)

    @property
    def c_start(self) -> str:
        return _c_number(self.start)


def _xml_number(x: float) -> str:
    if math.isinf(x):
        return "INF" if x > 0 else "-INF"
    return repr(float(x))


def _c_number(x: float) -> str:
    if math.isinf(x):
        return "HUGE_VAL" if x > 0 else "(-HUGE_VAL)"
    return repr(float(x))


def c_string(text: str) -> str:
    """``text`` as the inside of a C string literal: printable ASCII as is (but ``"``, ``\\`` and ``?``,
    the last for trigraphs), every other byte of its UTF-8 as a three-digit octal escape."""
    out = []
    for b in text.encode("utf-8"):
        ch = chr(b)
        out.append(ch if 0x20 <= b < 0x7F and ch not in '"\\?' else f"\\{b:03o}")
    return "".join(out)


_XML_BAD = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ufffe\uffff\ud800-\udfff]")


def xml_attribute(text: str) -> str:
    """``text`` escaped for a double-quoted XML attribute; characters XML 1.0 cannot hold become U+FFFD,
    tabs and line breaks character references (an attribute's own would be normalised to spaces)."""
    text = _XML_BAD.sub("\ufffd", str(text))
    for a, b in (("&", "&amp;"), ("<", "&lt;"), (">", "&gt;"), ('"', "&quot;"), ("'", "&apos;")):
        text = text.replace(a, b)
    return text.replace("\t", "&#9;").replace("\n", "&#10;").replace("\r", "&#13;")


UNITS = {
    "m": ({"m": 1}, ""),
    "m/s": ({"m": 1, "s": -1}, ""),
    "m/s2": ({"m": 1, "s": -2}, ""),
    "rad": ({"rad": 1}, "deg"),
    "rad/s": ({"rad": 1, "s": -1}, "deg/s"),
    "rad/s2": ({"rad": 1, "s": -2}, "deg/s2"),
    "N": ({"kg": 1, "m": 1, "s": -2}, ""),
    "N.m": ({"kg": 1, "m": 2, "s": -2}, ""),
    "Pa": ({"kg": 1, "m": -1, "s": -2}, ""),
    "A": ({"A": 1}, ""),
    "s": ({"s": 1}, ""),
    "1": ({}, ""),
}


def identifier_of(model: ActuatorModel) -> str:
    """The FMU's modelIdentifier (a C identifier and a file name): emaspec_ and the actuator id's letters."""
    return "emaspec_" + re.sub(r"[^A-Za-z0-9]", "_", model.actuator_id)[:48]


def variables(model: ActuatorModel) -> list[Var]:
    """Every variable of the FMU, in value-reference order, each described with the requirement it comes from."""
    pu = model.position_unit
    su, au = f"{pu}/s", f"{pu}/s2"
    frame = "hinge" if model.frame == "hinge" else "actuator"
    out: list[Var] = []

    def add(key: str, *args, **kw) -> None:
        out.append(Var(key, *args, key=key, **kw))

    lim = model.speed_limit, model.acceleration_limit
    add(
        "natural_frequency",
        "parameter",
        "fixed",
        "rad/s",
        f"Loop natural frequency wn [rad/s]; from {model.wn.source}",
        model.wn.value,
        "exact",
    )
    add(
        "damping",
        "parameter",
        "fixed",
        "1",
        f"Loop damping ratio xi [-]; from {model.xi.source}",
        model.xi.value,
        "exact",
    )
    add(
        "speed_limit",
        "parameter",
        "fixed",
        su,
        f"Speed saturation V in the {frame} frame, {model.limits_source} ({lim[0].note}); from {lim[0].source}",
        lim[0].value,
        "exact",
    )
    add(
        "acceleration_limit",
        "parameter",
        "fixed",
        au,
        f"Acceleration saturation A in the {frame} frame, {model.limits_source} ({lim[1].note}); from {lim[1].source}",
        lim[1].value,
        "exact",
    )
    if model.travel is not None:
        lo, hi = model.travel
        add(
            "position_min",
            "parameter",
            "fixed",
            pu,
            f"Lower end stop in the {frame} frame; from {lo.source}",
            lo.value,
            "exact",
        )
        add(
            "position_max",
            "parameter",
            "fixed",
            pu,
            f"Upper end stop in the {frame} frame; from {hi.source}",
            hi.value,
            "exact",
        )
    add(
        "initial_position",
        "parameter",
        "fixed",
        pu,
        f"Position at the start, {frame} frame (at rest unless initial_speed)",
        0.0,
        "exact",
    )
    add("initial_speed", "parameter", "fixed", su, f"Speed at the start, {frame} frame", 0.0, "exact")
    add(
        "test_amplitude",
        "parameter",
        "fixed",
        pu,
        f"Amplitude of a test sine added to the demand, {frame} frame (the harmonic requirements' "
        "excitation, evaluated at the RK4 stages as emaspec's verification); 0: none",
        0.0,
        "exact",
    )
    add("test_frequency", "parameter", "fixed", "rad/s", "Angular frequency of the test sine [rad/s]", 0.0, "exact")
    add(
        "internal_step",
        "parameter",
        "fixed",
        "s",
        "Co-Simulation: largest RK4 step inside a communication step [s]; 0: one step per fmi2DoStep "
        f"(emaspec's verification runs at {model.step:g} s)",
        0.0,
        "exact",
    )
    hinge_in = model.demand_frame == "hinge"
    if hinge_in:
        add(
            "demand",
            "input",
            "continuous",
            "rad",
            "Hinge deflection demand beta* [rad] from the flight control laws",
            0.0,
        )
    else:
        add("demand", "input", "continuous", pu, "Actuator position demand x* (about neutral)", 0.0)
    if model.has_hinge and (model.load or model.kinematics is not None):
        add(
            "external_hinge_moment",
            "input",
            "continuous",
            "N.m",
            "Hinge moment the actuator must apply besides eq 12 (positive in +beta) [N*m]",
            0.0,
        )
    if model.load:
        add("dynamic_pressure", "input", "continuous", "Pa", "Dynamic pressure q [Pa] (load model, paper eq 12)", 0.0)
        add(
            "angle_of_attack",
            "input",
            "continuous",
            "rad",
            "Wing angle of attack alpha [rad] (load model, paper eq 12)",
            0.0,
        )
    ids = ", ".join(model.requirement_ids[:40])
    add(
        "state_position",
        "local",
        "continuous",
        pu,
        f"Loop position in the {frame} frame (state); reference model of {ids}",
        None,
        "calculated",
    )
    add("state_speed", "local", "continuous", su, f"Loop speed in the {frame} frame (state)", None, "calculated")
    add("der_position", "local", "continuous", su, "Derivative of state_position", None, "calculated")
    add(
        "der_speed",
        "local",
        "continuous",
        au,
        "Derivative of state_speed: the loop's saturated acceleration",
        None,
        "calculated",
    )
    out[-2].name, out[-1].name = "der(state_position)", "der(state_speed)"
    au_unit = model.actuator_unit
    kin = model.kinematics.source if model.kinematics else "dynamics"
    if model.has_actuator:
        add(
            "actuator_position",
            "output",
            "continuous",
            au_unit,
            f"Actuator position about neutral (rod or shaft); {kin}",
            None,
        )
        add("actuator_speed", "output", "continuous", f"{au_unit}/s", f"Actuator speed; {kin}", None)
        add("actuator_acceleration", "output", "continuous", f"{au_unit}/s2", f"Actuator acceleration; {kin}", None)
    if model.has_hinge:
        add("hinge_angle", "output", "continuous", "rad", f"Surface deflection beta [rad]; {kin}", None)
        add("hinge_rate", "output", "continuous", "rad/s", f"Surface rate [rad/s]; {kin}", None)
        add("hinge_acceleration", "output", "continuous", "rad/s2", f"Surface acceleration [rad/s2]; {kin}", None)
    if hinge_in and model.frame == "actuator":
        add(
            "actuator_demand",
            "output",
            "continuous",
            au_unit,
            f"The hinge demand through the kinematics: the loop's demand; {kin}",
            None,
        )
    if model.has_hinge and (model.load or model.kinematics is not None):
        add(
            "hinge_moment",
            "output",
            "continuous",
            "N.m",
            "Hinge moment the actuator applies (paper eq 12 plus the input) [N*m]",
            None,
        )
    if model.kinematics is not None:
        force_unit = "N" if au_unit == "m" else "N.m"
        add(
            "actuator_force",
            "output",
            "continuous",
            force_unit,
            f"Actuator load F = T / lam (positive in extension); {kin}",
            None,
        )
    if model.motor is not None and model.has_actuator:
        add(
            "motor_torque",
            "output",
            "continuous",
            "N.m",
            "Motor torque K_m I = J a/k + F k/eta (paper eq 2) [N*m]; motor, transmission",
            None,
        )
        add(
            "motor_current",
            "output",
            "continuous",
            "A",
            "Motor current I = torque / K_m [A]; motor.torque_constant",
            None,
        )
    for i, v in enumerate(out):
        v.vr, v.index = i, i + 1
    by = {v.key: v for v in out}
    by["der_position"].derivative = by["state_position"].index
    by["der_speed"].derivative = by["state_speed"].index
    if model.load:
        names = ", ".join(f"{i + 1} {p.name}" for i, p in enumerate(model.load))
        out.append(
            Var(
                "flight_phase",
                "parameter",
                "fixed",
                "",
                f"Flight phase of the load model: {names}",
                1,
                "exact",
                "Integer",
                0,
                len(out) + 1,
                key="flight_phase",
                max=len(model.load),
            )
        )
    return out


def _template_env() -> jinja2.Environment:
    here = Path(__file__).resolve().parent.parent
    dirs = [here / "templates" / "fmu", here.parent / "templates" / "fmu"]
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader([str(d) for d in dirs if d.is_dir()]),
        undefined=jinja2.StrictUndefined,
        keep_trailing_newline=True,
        autoescape=False,
    )
    env.filters["xa"] = xml_attribute
    return env


def render_sources(model: ActuatorModel) -> dict[str, bytes]:
    """{archive path: bytes} of the source FMU: modelDescription.xml and sources/<identifier>.c."""
    env = _template_env()
    vs = variables(model)
    reals = [v for v in vs if v.type == "Real"]
    m = {v.key: v.vr for v in reals}
    identifier = identifier_of(model)
    k = _kinematics_context(model)
    phases = [
        {
            "k_c": repr(p.k_c),
            "k_alpha": repr(p.k_alpha),
            "k_beta": repr(p.k_beta if p.k_beta is not None else 0.0),
            "table": [(repr(q), repr(kb)) for q, kb in p.table],
        }
        for p in model.load
    ]
    motor = None
    if model.motor is not None:
        mo = model.motor
        motor = {
            "inertia": repr(mo.rotor_inertia),
            "ratio": repr(mo.ratio),
            "efficiency": repr(mo.efficiency),
            "torque_constant": repr(mo.torque_constant),
        }
    phase_vr = next((v.vr for v in vs if v.type == "Integer"), 0xFFFFFFFF)
    c = env.get_template("model.c.j2").render(
        version=__version__,
        identifier=identifier,
        guid=model.guid,
        c_name=c_string(f"{model.actuator_id} {model.name}"),
        n_real=len(reals),
        reals=reals,
        phase_vr=phase_vr,
        phases=phases,
        kin=k["kind"] if k else "",
        k=k or {},
        m=m,
        frame=model.frame,
        motor=motor,
        hinge_demand_into_actuator=model.demand_frame == "hinge" and model.frame == "actuator",
    )
    used = sorted({v.unit for v in vs if v.unit})
    units = [{"name": u, "base": sorted(UNITS[u][0].items()), "deg": UNITS[u][1]} for u in used]
    outputs = [v.index for v in vs if v.causality == "output"]
    derivatives = [v.index for v in vs if v.derivative]
    initial = [v.index for v in vs if v.causality == "output" or v.initial == "calculated"]
    xml = env.get_template("modelDescription.xml.j2").render(
        version=__version__,
        identifier=identifier,
        guid=model.guid,
        model_name=f"{model.actuator_id} {model.name}",
        description=f"The specified actuator {model.actuator_id}: the reference model of the dynamic requirements "
        f"(paper fig 7 nested loops, limits {model.limits_source}); spec sha256 {model.spec_sha256}",
        date=model.date or "1980-01-01",
        units=units,
        variables=vs,
        outputs=outputs,
        derivatives=derivatives,
        initial_unknowns=sorted(set(initial)),
        indicators=3 if model.travel is not None else 0,
        step=repr(model.step),
        stop_time="1.0",
    )
    return {"modelDescription.xml": xml.encode("utf-8"), f"sources/{identifier}.c": c.encode("utf-8")}


def _kinematics_context(model: ActuatorModel) -> dict | None:
    kin = model.kinematics
    if kin is None:
        return None
    link = kin.linkage
    if link.three_bar is not None:
        b = link.three_bar
        return {
            "kind": "three_bar",
            "arm": repr(b.arm),
            "arm_angle": repr(b.arm_angle),
            "pivot_x": repr(b.pivot_x),
            "pivot_y": repr(b.pivot_y),
            "zero": repr(kin.zero),
            "sign": repr(kin.inverse_sign),
            "rho": repr(math.hypot(b.pivot_x, b.pivot_y)),
            "gamma": repr(math.atan2(b.pivot_y, b.pivot_x)),
        }
    if link.four_bar is not None:
        f, inv = link.four_bar, link.inverse
        return {
            "kind": "four_bar",
            "crank": repr(f.crank),
            "coupler": repr(f.coupler),
            "rocker": repr(f.rocker),
            "ground": repr(f.ground),
            "branch": repr(float(f.branch)),
            "inv_branch": repr(float(inv.branch)),
            "rocker_zero": repr(link.rocker_zero),
            "crank_zero": repr(link.crank_zero),
            "zero": repr(kin.zero),
        }
    return {"kind": "fixed_ratio", "ratio": repr(link.ratio_value)}


def platform_folder() -> str:
    """The FMI 2.0 binaries folder of this platform (linux64, darwin64, win64)."""
    bits = "64" if sys.maxsize > 2**32 else "32"
    if sys.platform.startswith("linux"):
        return f"linux{bits}"
    if sys.platform == "darwin":
        return f"darwin{bits}"
    return f"win{bits}"


def find_compiler() -> str | None:
    """The C compiler to build with: $CC if set (empty: none), else cc, gcc or clang on PATH."""
    cc = os.environ.get("CC")
    if cc is not None:
        return shutil.which(cc) if cc else None
    return next((p for p in map(shutil.which, COMPILERS) if p), None)


def fmi_headers() -> Path | None:
    """The FMI 2.0 headers of the installed fmpy (fmpy/c-code), or None without fmpy."""
    try:
        import fmpy
    except ImportError:
        return None
    folder = Path(fmpy.__file__).parent / "c-code"
    return folder if (folder / "fmi2Functions.h").is_file() else None


def compile_binary(files: dict[str, bytes], identifier: str, compiler: str, headers: Path) -> bytes:
    """The shared library of the source FMU ``files``; UsageError with the compiler's first lines where it fails."""
    suffix = ".dll" if sys.platform == "win32" else (".dylib" if sys.platform == "darwin" else ".so")
    with tempfile.TemporaryDirectory(prefix="emaspec-fmu-") as tmp:
        src = Path(tmp) / f"{identifier}.c"
        src.write_bytes(files[f"sources/{identifier}.c"])
        out = Path(tmp) / f"{identifier}{suffix}"
        # the file prefix map keeps the temporary folder's name out of the binary: the same bytes each time
        cmd = [compiler, *CFLAGS, f"-ffile-prefix-map={tmp}=.", f"-I{headers}", "-o", str(out), str(src), "-lm"]
        try:
            done = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        except (OSError, subprocess.TimeoutExpired) as exc:
            raise UsageError(f"{compiler}: cannot compile the FMU: {exc}") from None
        if done.returncode != 0 or not out.is_file():
            said = " ".join(done.stderr.split())[:300]
            raise UsageError(f"{compiler}: compiling the FMU failed (exit {done.returncode}): {said}")
        return out.read_bytes()


def binary_path(identifier: str) -> str:
    suffix = ".dll" if sys.platform == "win32" else (".dylib" if sys.platform == "darwin" else ".so")
    return f"binaries/{platform_folder()}/{identifier}{suffix}"


@dataclass(frozen=True)
class BuiltFmu:
    """An FMU archive's bytes, its platforms (empty: source only) and why it has no binary."""

    data: bytes
    platforms: tuple[str, ...]
    warning: str = ""


def build_fmu(model: ActuatorModel, compile: bool = True) -> BuiltFmu:
    """The FMU archive of ``model``: sources always, a binary for this platform where a compiler is found."""
    files = render_sources(model)
    identifier = identifier_of(model)
    platforms: tuple[str, ...] = ()
    warning = ""
    if compile:
        compiler, headers = find_compiler(), fmi_headers()
        if compiler is None:
            warning = "no C compiler found (cc, gcc, clang or $CC): the FMU holds its sources only"
        elif headers is None:
            warning = "fmpy is not installed (its FMI 2.0 headers build the binary): the FMU holds its sources only"
        else:
            files[binary_path(identifier)] = compile_binary(files, identifier, compiler, headers)
            platforms = (platform_folder(),)
    return BuiltFmu(zip_bytes(files), platforms, warning)


def zip_bytes(files: dict[str, bytes]) -> bytes:
    """A zip of ``files`` with sorted entries, a fixed date and fixed modes: the same files, the same bytes."""
    buf = io.BytesIO()
    folders = sorted({"/".join(p.split("/")[:i]) + "/" for p in files for i in range(1, p.count("/") + 1)})
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as zf:
        for name in sorted([*folders, *files]):
            info = zipfile.ZipInfo(name, ZIP_DATE)
            info.create_system = 3  # unix: the modes below are read
            if name.endswith("/"):
                info.external_attr = (0o40755 << 16) | 0x10
                zf.writestr(info, b"")
            else:
                info.external_attr = (0o100755 if name.startswith("binaries/") else 0o100644) << 16
                info.compress_type = zipfile.ZIP_DEFLATED
                zf.writestr(info, files[name], compresslevel=9)
    return buf.getvalue()
