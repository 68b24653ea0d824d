"""The specified actuator as a model: what the FMU and the python-control system are built from.

``ActuatorModel`` gathers, from the analyses emaspec already runs, the one model the
document specifies (paper 4.1-4.3): the saturated second-order loop of fig 7 (wn, xi, the
speed and acceleration limits), the end stops, the frame of ``dynamics.at``, the
kinematics between hinge and actuator, the hinge-load model (eq 12) and the motor (eq 2).
Every value carries the requirement it comes from (emaspec.spec.ids), for the FMU's
variable descriptions. SI inside, as everywhere in emaspec.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass, field

from emaspec.analyses import kinematics as akin
from emaspec.analyses import verification as ver
from emaspec.analyses.dynamics import DynamicsResult
from emaspec.analyses.motor import efficiency, output_ratio
from emaspec.errors import EmaspecError
from emaspec.spec import ids
from emaspec.spec.model import Spec
from emaspec.spec.yamlsource import path_text

LIMIT_CHOICES = ("verified", "stated")


class ModelError(EmaspecError, ValueError):
    """The spec lacks what the model asked for needs (exit 1): ``where`` locates it, the message says what to add."""

    def __init__(self, where: str, message: str) -> None:
        super().__init__(f"{where}: {message}")
        self.where = where


@dataclass(frozen=True)
class Sourced:
    """A model parameter and where it comes from: a requirement id, or a spec path. value in SI."""

    value: float
    source: str  # requirement id (TVC-01-STEP-1-TIME) or spec path (dynamics.damping)
    note: str = ""


@dataclass(frozen=True)
class Kinematics:
    """The hinge <-> actuator mechanism (paper 4.3) and its zero: actuator positions are output(beta) - zero."""

    linkage: akin.Linkage
    zero: float  # output at zero deflection [m or rad]
    hinge_range: tuple[float, float]  # [rad]
    source: str  # spec path of the mechanism
    # 3-bar inverse (actuator length -> deflection): the branch of phi = gamma + sign * acos(...)
    inverse_sign: float = 1.0
    # 4-bar inverse (crank angle -> deflection): the forward Freudenstein rocker angle
    rocker_zero: float = 0.0

    def output(self, beta: float) -> float:
        """Actuator position [m or rad] about its neutral at deflection beta [rad] (analyses.kinematics)."""
        return float(self.linkage.output(beta)) - self.zero

    def ratio(self, beta: float) -> float:
        """lam = d output / d beta [m/rad or rad/rad]."""
        return float(self.linkage.ratio(beta))

    def ratio_slope(self, beta: float) -> float:
        """d lam / d beta [m/rad^2 or rad/rad^2]."""
        return float(self.linkage.ratio_slope(beta))


@dataclass(frozen=True)
class LoadPhase:
    """Eq 12 coefficients of one flight phase: k_c [N*m/Pa], k_alpha, k_beta [N*m/(Pa*rad)] or a table k_beta(q)."""

    name: str
    k_c: float
    k_alpha: float
    k_beta: float | None
    table: tuple[tuple[float, float], ...] = ()  # ([Pa], [N*m/(Pa*rad)]) pairs, q increasing


@dataclass(frozen=True)
class Motor:
    """The stated motor reflected to the actuator output (paper eq 2).

    torque_constant K_m [N*m/A], rotor_inertia J [kg*m^2], ratio k [m/rad or rad/rad] output
    per motor radian, efficiency eta [-] (1 where not stated), max_current [A] or None.
    """

    torque_constant: float
    rotor_inertia: float
    ratio: float
    efficiency: float
    max_current: float | None


@dataclass(frozen=True)
class ActuatorModel:
    """The specified actuator: the fig 7 loop in the frame of ``dynamics.at``, its kinematics, load and motor.

    wn [rad/s], xi [-], speed_limit [m/s or rad/s], acceleration_limit [m/s^2 or rad/s^2]
    (inf: no limit), travel [m or rad] or None (no end stop), step [s] emaspec's verification
    step (1 / dynamics.verification.sample_rate).
    """

    actuator_id: str
    name: str
    frame: str  # "actuator" or "hinge": the loop's frame (dynamics.at)
    position_unit: str  # "m" or "rad"
    wn: Sourced
    xi: Sourced
    speed_limit: Sourced
    acceleration_limit: Sourced
    limits: str  # "verified" or "stated": which pair was asked for
    limits_source: str  # FilterLimits.source or "stated"
    step: float
    travel: tuple[Sourced, Sourced] | None
    kinematics: Kinematics | None
    load: tuple[LoadPhase, ...] = ()
    motor: Motor | None = None
    spec_sha256: str = ""
    date: str = ""  # ISO date of the generation (the document's date)
    requirement_ids: tuple[str, ...] = field(default=())  # the dynamic requirements this model is the reference of

    @property
    def guid(self) -> str:
        """A GUID from the spec's digest, the model options and emaspec's version (which writes the
        modelDescription): the same spec, the same GUID; another model description, another GUID."""
        from emaspec import __version__

        h = hashlib.sha256(f"{self.spec_sha256}|{self.limits}|emaspec {__version__}".encode()).hexdigest()
        return f"{{{h[0:8]}-{h[8:12]}-{h[12:16]}-{h[16:20]}-{h[20:32]}}}"

    @property
    def demand_frame(self) -> str:
        """The frame of the demand input: the hinge wherever it is reachable (the aircraft loop's)."""
        return "hinge" if self.frame == "hinge" or self.kinematics is not None else "actuator"

    @property
    def has_hinge(self) -> bool:
        return self.frame == "hinge" or self.kinematics is not None

    @property
    def has_actuator(self) -> bool:
        return self.frame == "actuator" or self.kinematics is not None

    @property
    def has_force(self) -> bool:
        """Hinge moment to rod force needs the ratio: the kinematics, or a hinge frame without it (moment only)."""
        return self.kinematics is not None

    @property
    def actuator_unit(self) -> str:
        if self.kinematics is not None:
            return self.kinematics.linkage.unit
        return self.position_unit if self.frame == "actuator" else "rad"


def _id_of_path(spec: Spec) -> dict[str, str]:
    return {path_text(r.path): r.id for r in ids.requirement_ids(spec)}


def _source(table: dict[str, str], path: str) -> str:
    """The requirement id of a governing path (``dynamics.steps[0].response_time``), else the path itself."""
    if path in table:
        return table[path]
    stem = path.rsplit(".", 1)[0] if path.endswith((".to", ".from")) else path
    hits = [i for p, i in table.items() if p.startswith(stem + ".")]
    return hits[0] if hits else path


def build_model(
    spec: Spec,
    dynamics: DynamicsResult | None,
    verification: ver.VerificationResult | None,
    *,
    file: str = "<spec>",
    where=None,
    limits: str = "verified",
    spec_sha256: str = "",
    date: str = "",
) -> ActuatorModel:
    """The ActuatorModel of a checked spec from its analyses; ModelError where a needed part is missing.

    ``where(path)`` gives ``file:line:col`` of a spec path (CheckContext.where), for messages.
    ``limits``: "verified" (the pair the document states, verified strictly in the time domain:
    emaspec.analyses.verification.document_limits; else the least verified pair, or what
    filter_limits falls back to) or "stated" (the spec's limits in the dynamics' frame).
    """
    at = (lambda path: where(path)) if where else (lambda path: file)
    top = f"{file}:1:1"
    if limits not in LIMIT_CHOICES:
        raise ModelError(top, f"--limits {limits!r}: choose verified or stated")
    if spec.dynamics is None or dynamics is None:
        raise ModelError(top, "no dynamics: add a dynamics section (harmonic bands or steps) to derive wn and xi")
    if not dynamics.feasible or dynamics.natural_frequency is None or dynamics.damping is None:
        raise ModelError(
            _safe(at, ("dynamics",), top),
            "the dynamic requirements have no feasible (wn, xi): fix the conflict `emaspec check` reports",
        )
    table = _id_of_path(spec)
    frame = spec.dynamics.at
    nat, damp = dynamics.natural_frequency, dynamics.damping
    wn = Sourced(nat.value, _source(table, nat.governed_by), "least natural frequency meeting every requirement")
    xi_source = "dynamics.damping" if damp.governed_by == "dynamics.damping" else _source(table, damp.governed_by)
    xi = Sourced(damp.value, xi_source)
    if limits == "stated":
        stated = ver.stated_limits(spec)
        if stated is None:
            raise ModelError(
                _safe(at, ("limits",), top),
                f"--limits stated: the spec states no limits.{frame}.max_speed and max_acceleration; "
                "add both, or export the verified limits (--limits verified)",
            )
        speed = Sourced(stated[0], ids.limit_id(spec, frame, "max_speed"), "stated")
        accel = Sourced(stated[1], ids.limit_id(spec, frame, "max_acceleration"), "stated")
        source = "stated"
    else:
        document = ver.document_limits(spec, dynamics, verification) if verification is not None else None
        if document is not None:
            # the pair the document states (issue 20 item 1): the least verified pair meets some
            # requirement only within the simulation's tolerance (TVC's STEP-4-TIME, 0.5710866 s against
            # 0.571 s) and the aileron's stated 70 mm/s needs 615.3 mm/s^2, so the model carries the floors
            # raised until every requirement is met strictly and rounded up to the digits shown
            how = "the document's normative limit, verified strictly"
            speed = Sourced(document[0], ids.limit_id(spec, frame, "max_speed"), how)
            accel = Sourced(document[1], ids.limit_id(spec, frame, "max_acceleration"), how)
            source = "verified"
        elif verification is not None and verification.limits is not None:
            pair = verification.limits
            speed = Sourced(pair.speed, _source(table, pair.speed_bounded_by), "verified least pair")
            accel = Sourced(pair.acceleration, _source(table, pair.acceleration_bounded_by), "verified least pair")
            source = "verified"
        else:
            fl = ver.filter_limits(spec, dynamics, verification)
            speed = Sourced(fl.speed, ids.limit_id(spec, frame, "max_speed"), fl.note)
            accel = Sourced(fl.acceleration, ids.limit_id(spec, frame, "max_acceleration"), fl.note)
            source = fl.source
    kinematics = _kinematics(spec, at, top)
    travel = _travel(spec, frame, kinematics)
    load = _load(spec)
    motor = _motor(spec)
    dyn_ids = tuple(r.id for r in ids.requirement_ids(spec) if r.path[0] == "dynamics")
    return ActuatorModel(
        actuator_id=spec.actuator.id,
        name=spec.actuator.name or spec.actuator.id,
        frame=frame,
        position_unit=dynamics.position_unit,
        wn=wn,
        xi=xi,
        speed_limit=speed,
        acceleration_limit=accel,
        limits=limits,
        limits_source=source,
        step=1.0 / spec.dynamics.verification.sample_rate,
        travel=travel,
        kinematics=kinematics,
        load=load,
        motor=motor,
        spec_sha256=spec_sha256,
        date=date,
        requirement_ids=dyn_ids,
    )


def _safe(at, path, default: str) -> str:
    try:
        return at(path)
    except Exception:  # a path the source map does not hold: the file's top
        return default


def _kinematics(spec: Spec, at, top: str) -> Kinematics | None:
    link = akin.linkage(spec)
    if link is None:
        return None
    rng = akin.hinge_range(spec)
    mech = spec.kinematics.mechanism
    if rng is None:
        raise ModelError(
            _safe(at, ("kinematics", mech), top),
            f"kinematics.{mech} has no hinge_range and limits.hinge.travel is not stated: add one",
        )
    zero = float(link.output(0.0))
    sign, rocker_zero = 1.0, 0.0
    if link.three_bar is not None:
        b = link.three_bar
        gamma = math.atan2(b.pivot_y, b.pivot_x)
        sign = 1.0 if math.sin(b.arm_angle - gamma) >= 0.0 else -1.0
    if link.four_bar is not None:
        rocker_zero = link.rocker_zero
    return Kinematics(link, zero, tuple(rng[1]), f"kinematics.{mech}", sign, rocker_zero)


def _travel(spec: Spec, frame: str, kinematics: Kinematics | None) -> tuple[Sourced, Sourced] | None:
    """End stops in the loop's frame: limits.<frame>.travel, else for the hinge the kinematics' range."""
    section = getattr(spec.limits, frame) if spec.limits else None
    if section is not None and section.travel is not None:
        tid = ids.limit_id(spec, frame, "travel")
        return Sourced(section.travel[0], tid), Sourced(section.travel[1], tid)
    if frame == "hinge" and kinematics is not None:
        lo, hi = kinematics.hinge_range
        return Sourced(lo, kinematics.source + ".hinge_range"), Sourced(hi, kinematics.source + ".hinge_range")
    return None


def _load(spec: Spec) -> tuple[LoadPhase, ...]:
    if spec.load is None:
        return ()
    out = []
    for p in spec.load.phases:
        table = tuple((float(q), float(k)) for q, k in p.k_beta_table) if p.k_beta_table else ()
        out.append(LoadPhase(p.name, p.k_c, p.k_alpha, p.k_beta, table))
    return tuple(out)


def _motor(spec: Spec) -> Motor | None:
    m = spec.motor
    if m is None or m.torque_constant is None or m.rotor_inertia is None:
        return None
    k = output_ratio(spec)
    if k is None:
        return None
    return Motor(m.torque_constant, m.rotor_inertia, k, efficiency(spec)[0], m.max_current)


def model_of_file(path, limits: str = "verified") -> ActuatorModel:
    """Check the spec at ``path`` and build its model; ModelError (exit 1) where it has error findings."""
    from emaspec.fileio import sha256_of
    from emaspec.runner import check_file

    report = check_file(path)
    errors = [f for f in report.findings if f.level == "error"]
    if errors or report.context is None:
        first = errors[0] if errors else None
        where = f"{first.file}:{first.line}:{first.column}" if first else f"{path}:1:1"
        said = f"{first.code} {first.message}" if first else "it did not load"
        raise ModelError(where, f"the spec has errors ({said}); `emaspec check` lists them all")
    ctx = report.context
    dynamics = ctx.dynamics()
    verification = ctx.verification() if dynamics else None
    return build_model(
        ctx.spec,
        dynamics,
        verification,
        file=str(path),
        where=ctx.where,
        limits=limits,
        spec_sha256=sha256_of(path),
        date=generation_date(ctx.spec),
    )


def generation_date(spec: Spec) -> str:
    """The FMU's date, the document's (emaspec.report.build.document_date, a layer above): the document
    section's, else SOURCE_DATE_EPOCH's (UsageError where it is not a date), else today (UTC)."""
    import datetime

    from emaspec.sourcedate import source_date

    given = spec.document.current_date if spec.document is not None else None
    if given is not None:
        return given.isoformat()
    epoch = source_date()
    return (epoch or datetime.datetime.now(datetime.UTC).date()).isoformat()
