"""Spec format v1: the pydantic model of an emaspec YAML spec. SI floats inside.

Every physical field accepts a number (SI) or a string with units ("70 mm/s"); its
description names the SI unit it is stored in, in brackets. Unknown keys are errors.

Frames: a value "at the actuator" is linear or rotary as ``actuator.motion`` says; a
value "at the hinge" is always rotary (a control-surface deflection and its moment).
``dynamics.at`` says which frame the dynamic requirements are written in.
"""

# No ``from __future__ import annotations`` here: pydantic would evaluate each of the
# fields' ~200 annotations from its string (compile and eval) when the model is built,
# 15 ms of every `emaspec check`; Python's own evaluation at class creation costs nothing.
import datetime
import math
import re
from typing import Annotated, Any, Literal, Self

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    PrivateAttr,
    StringConstraints,
    WrapValidator,
    model_validator,
)
from pydantic_core import PydanticCustomError

from emaspec import units as u
from emaspec.spec.quantity import Gain, motion_quantity, quantity
from emaspec.spec.yamlsource import MAX_CODES

FORMAT_VERSION = 1

IDENTIFIER_PATTERN = r"^[A-Za-z_][A-Za-z0-9_.-]*$"
IDENTIFIER_MAX = 64
Identifier = Annotated[
    str,
    Field(
        pattern=IDENTIFIER_PATTERN,
        max_length=IDENTIFIER_MAX,
        description="Stable identifier: a letter or _, then letters, digits, _ . - (valid as an XML ID).",
    ),
]


# ---- values that may carry their requirement's own identifier ---------------------------------
#
# A requirement-bearing value takes the plain form (``max_speed: 70 mm/s``) or the mapping
# ``max_speed: {value: 70 mm/s, id: LIM-SPEED}``. The field then holds the plain value (an SI
# float, or the pair of a travel) like any other, and its section keeps the id: ``id_of(name)``.


class _WithId:
    """A validated value and the identifier written beside it (only between the two validators)."""

    def __init__(self, value: Any, ident: str | None) -> None:
        self.value, self.id = value, ident


def _accept_id(value: Any, handler):
    if not isinstance(value, dict):
        return handler(value)
    extra = sorted(set(value) - {"value", "id"})
    if extra or "value" not in value:
        raise PydanticCustomError(
            "id_form",
            "takes a value, or the mapping {form}{why}",
            {"form": "{value: ..., id: ...}", "why": f' (unknown key "{extra[0]}")' if extra else ' (no "value")'},
        )
    ident = value.get("id")
    if ident is not None and not (
        isinstance(ident, str) and re.fullmatch(IDENTIFIER_PATTERN, ident) and len(ident) <= IDENTIFIER_MAX
    ):
        raise PydanticCustomError(
            "id_form",
            "id must be a letter or _, then letters, digits, _ . - (at most {n} characters), got {shown}",
            {"n": IDENTIFIER_MAX, "shown": repr(ident)},
        )
    return _WithId(handler(value["value"]), ident)


class _IdJsonSchema:
    """The JSON Schema of an identifiable value: its own, or {value: its own, id: Identifier}."""

    def __get_pydantic_json_schema__(self, core_schema, handler):
        plain = handler(core_schema)
        stated = {
            "type": "object",
            "properties": {
                "value": plain,
                "id": {"type": "string", "pattern": IDENTIFIER_PATTERN, "maxLength": IDENTIFIER_MAX},
            },
            "required": ["value"],
            "additionalProperties": False,
        }
        description = plain.get("description", "")
        return {"anyOf": [plain, stated], "description": description}


def identifiable(field_type):
    """``field_type``, also accepted as ``{value: ..., id: ...}`` (the requirement's own identifier)."""
    return Annotated[field_type, WrapValidator(_accept_id), _IdJsonSchema()]


# ---- counts and dates: strict, as pydantic's strict mode, with a message that says what to write ----
#
# pydantic's lax int took ``true`` as 1, ``2.0`` as 2 and ``"20000"`` as 20000, and had no upper
# bound (2**63 flights passed); its lax date took a number as seconds since 1970 (``date: 0`` was
# 1970-01-01). Counts are held to the magnitude window of every value (units.MAGNITUDE).
MAX_COUNT = int(u.MAGNITUDE[1])


def _shown_value(value: Any) -> str:
    """A written value as messages show it: YAML's true/false, a string in double quotes."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, datetime.datetime):
        return f"{value.isoformat()} (a date and a time)"
    return f'"{value}"' if isinstance(value, str) else repr(value)


def _strict_count(value: Any) -> Any:
    """A count as written: an integer (a float without a fraction: ``2.0e+4``), never a boolean
    or a string; at most MAX_COUNT. The field's own bounds (pydantic's gt/ge/le) follow."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        hint = ""
        if isinstance(value, str):
            try:
                number, unit = u.split_number(value)
            except u.QuantityError:
                number, unit = None, None
            if unit:
                hint = " (a count takes no unit)"
            elif number is not None and number.is_integer() and abs(number) <= MAX_COUNT:
                # YAML 1.1 reads 2e4 as a string: it takes a dot and a signed exponent (2.0e+4) to be a number
                hint = f" (a string: write the integer {int(number)})"
            elif number is not None:
                hint = " (a string; a count is a whole number of at most 1e15)"
        raise PydanticCustomError(
            "count_type",
            "must be a whole number, e.g. 20000, got {shown}{hint}",
            {"shown": _shown_value(value), "hint": hint},
        )
    if isinstance(value, float):
        if not math.isfinite(value):
            raise PydanticCustomError("non_finite", "must be a finite number, got {shown}", {"shown": repr(value)})
        if not value.is_integer():
            raise PydanticCustomError(
                "count_type", "must be a whole number, got {shown} (a fraction)", {"shown": repr(value)}
            )
        value = int(value)
    if abs(value) > MAX_COUNT:
        shown = repr(value) if len(str(value)) <= 24 else f"a number of {len(str(abs(value)))} digits"
        raise PydanticCustomError(
            "out_of_range",
            "must be at most {most} (the magnitude window of every value: no actuator's count comes near it), "
            "got {shown}",
            {"most": "1e15", "shown": shown},
        )
    return value


def whole(*, gt: int | None = None, ge: int | None = None, le: int = MAX_COUNT):
    """A field type: a strict integer (see _strict_count), ``gt``/``ge`` and ``le`` bounds. [-]"""
    bounds = {name: bound for name, bound in (("gt", gt), ("ge", ge), ("le", le)) if bound is not None}
    return Annotated[int, Field(strict=True, **bounds), BeforeValidator(_strict_count)]


_ISO_DATE = re.compile(r"\d{4}-\d{2}-\d{2}")


def _strict_date(value: Any) -> Any:
    """A date as written: a YAML date or an ISO 8601 string (2026-05-04), never a number."""
    if isinstance(value, datetime.date) and not isinstance(value, datetime.datetime):
        return value
    if isinstance(value, str) and _ISO_DATE.fullmatch(value.strip()):
        return value.strip()
    raise PydanticCustomError(
        "date_type", "must be a date, ISO 8601 (e.g. 2026-05-04), got {shown}", {"shown": _shown_value(value)}
    )


Date = Annotated[datetime.date, BeforeValidator(_strict_date)]


# The equivalent stall step is a bench test (written at 1 s a sample by --test-profiles): 10
# days is 864 000 samples, and 50 times the 5-time-constant settling of any motor (10-20 min)
MAX_STEP_DURATION = 864_000.0  # [s]

# The longest requirement lists, with their reason (the loader says it with the bound). A
# Bode table has tens of bands (the paper's 4) and a step table a handful; the fast check's
# conflict search scans them at each of the 597 damping values of its grid, so these keep it
# near a second.
MAX_BANDS = MAX_STEPS = 200
LIST_BOUNDS = {
    "ignore": f"there are under a hundred rules, and a list of codes is matched against every finding "
    f"(--select, --ignore and a configuration's lists hold {MAX_CODES} too)",
    "bands": "a Bode table has tens of bands at most (the paper's has 4); each one more slows the fast check",
    "steps": "a step table has a handful of steps (the paper's has 4); each one more slows the fast check",
}

# fields whose kind does not depend on a frame
Duration = quantity(u.TIME, gt=0)
NonNegativeDuration = quantity(u.TIME, ge=0)
Frequency = quantity(u.FREQUENCY, ge=0)
Angle = quantity(u.ANGLE)
Ratio = quantity(u.DIMENSIONLESS, gt=0)
Share = quantity(u.FRACTION, ge=0, le=1)
Force = quantity(u.FORCE, ge=0)
Torque = quantity(u.TORQUE, gt=0)
PositiveForce = quantity(u.FORCE, gt=0)
Temperature = quantity(u.TEMPERATURE, gt=0)

# fields whose kind follows the actuator's motion (frame "actuator")
ActuatorPosition = motion_quantity(u.LENGTH, u.ANGLE, "actuator")
ActuatorLoad = motion_quantity(u.FORCE, u.TORQUE, "actuator", gt=0)
ActuatorSpeed = motion_quantity(u.SPEED, u.ANGULAR_SPEED, "actuator", gt=0)
ActuatorAcceleration = motion_quantity(u.ACCELERATION, u.ANGULAR_ACCELERATION, "actuator", gt=0)
# ... and those that follow the frame the dynamics are written in (frame "dynamics")
DynamicsPosition = motion_quantity(u.LENGTH, u.ANGLE, "dynamics")
DynamicsAmplitude = motion_quantity(u.LENGTH, u.ANGLE, "dynamics", gt=0)


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)


class _Identified(_Section):
    """A section whose values may carry their own requirement identifier (see ``identifiable``)."""

    _ids: dict[str, str] = PrivateAttr(default_factory=dict)

    @model_validator(mode="after")
    def _keep_ids(self):
        ids = {}
        for name in type(self).model_fields:
            value = getattr(self, name)
            if isinstance(value, _WithId):
                if value.id is not None:
                    ids[name] = value.id
                object.__setattr__(self, name, value.value)
        self._ids = ids
        return self

    def id_of(self, name: str) -> str | None:
        """The identifier the spec gives the requirement of field ``name``, if any."""
        return self._ids.get(name)


class Actuator(_Section):
    """What the spec is about."""

    id: Identifier = Field(description="Actuator identifier, e.g. TVC-01.")
    name: str = Field(min_length=1, description="Human-readable name.")
    motion: Literal["linear", "rotary"] = Field(
        description="The actuator's own output: linear (a rod, values in m) or rotary (a shaft, values in rad)."
    )
    description: str | None = Field(None, description="Free text for the document's scope.")


class GainBounds(_Section):
    """Bounds on the Bode gain over a band (amplitude ratio of output to demand)."""

    min: Gain | None = Field(None, description='Lowest gain allowed: "-0.7 dB" or a ratio. [-]')
    max: Gain | None = Field(None, description='Highest gain allowed: "0.7 dB" or a ratio. [-]')


class PhaseBounds(_Section):
    """Bounds on the Bode phase over a band (negative: the output lags)."""

    min: Angle | None = Field(None, description='Largest lag allowed, e.g. "-75 deg". [rad]')
    max: Angle | None = Field(None, description="Largest lead allowed. [rad]")


class Band(_Section):
    """A frequency band of the harmonic (Bode) table and the bounds that hold over it."""

    id: Identifier | None = Field(None, description="Optional stable requirement ID.")
    from_: Frequency = Field(alias="from", description="Band start. [Hz]")
    to: Frequency = Field(description="Band end, above `from`. [Hz]")
    gain: GainBounds | None = Field(None, description="Gain bounds over the band.")
    phase: PhaseBounds | None = Field(None, description="Phase bounds over the band.")


class Harmonic(_Section):
    """Harmonic performance: the response to a sine demand of the given amplitude (paper table 1)."""

    amplitude: DynamicsAmplitude = Field(description="Demand amplitude x0* of the sine (paper eq 1). [m] or [rad]")
    bands: list[Band] = Field(
        min_length=1, max_length=MAX_BANDS, description="Frequency bands, in increasing order, not overlapping."
    )


class Step(_Section):
    """A step demand and its time-response requirements (paper table 2)."""

    id: Identifier | None = Field(None, description="Optional stable requirement ID.")
    from_: DynamicsPosition = Field(alias="from", description="Position before the step. [m] or [rad]")
    to: DynamicsPosition = Field(description="Demanded position. [m] or [rad]")
    response_time: Duration = Field(
        description="5 % response time t_r: the output enters 95-105 % of the step and stays. [s]"
    )
    overshoot: quantity(u.FRACTION, ge=0, lt=1, hint='; write a percentage like "13 %"') | None = Field(
        None, description='Largest overshoot, as a share of the step, e.g. "13 %". [-]'
    )


class Verification(_Section):
    """How `--deep` and `emaspec drivers` simulate the saturated model (paper fig 7)."""

    sample_rate: quantity(u.FREQUENCY, gt=0) = Field(10000.0, description="Fixed integration rate. [Hz]")
    lowest_frequency: quantity(u.FREQUENCY, gt=0) = Field(
        0.1, description="Where a band that starts at 0 Hz is first simulated. [Hz]"
    )
    points_per_band: whole(ge=2, le=50) = Field(5, description="Log-spaced points per band, edges included. [-]")


class Dynamics(_Section):
    """Dynamic performance requirements (paper section 4.1)."""

    at: Literal["actuator", "hinge"] = Field(
        "actuator", description="Frame the positions are written in: the actuator output or the surface hinge."
    )
    damping: quantity(u.DIMENSIONLESS, gt=0, le=10) | None = Field(
        None, description="Damping ratio xi of the second-order model, when the spec fixes it; else derived. [-]"
    )
    harmonic: Harmonic | None = Field(None, description="Harmonic (Bode) requirements.")
    steps: list[Step] = Field(default_factory=list, max_length=MAX_STEPS, description="Step-response requirements.")
    verification: Verification = Field(
        default_factory=Verification, description="Settings of the time-domain verification."
    )


_ID_NOTE = " Takes its requirement's own id as {value: ..., id: ...}."


class ActuatorLimits(_Identified):
    """Transient requirements stated directly at the actuator output (linear or rotary).

    Each value may carry its requirement's own identifier: ``max_speed: {value: 70 mm/s, id: LIM-SPEED}``.
    """

    max_load: identifiable(ActuatorLoad) | None = Field(
        None, description="Largest load to move. [N] or [N*m]" + _ID_NOTE
    )
    max_speed: identifiable(ActuatorSpeed) | None = Field(
        None, description="Largest speed. [m/s] or [rad/s]" + _ID_NOTE
    )
    max_acceleration: identifiable(ActuatorAcceleration) | None = Field(
        None, description="Largest acceleration. [m/s^2] or [rad/s^2]" + _ID_NOTE
    )
    stall_load: identifiable(ActuatorLoad) | None = Field(
        None, description="Load held at zero speed. [N] or [N*m]" + _ID_NOTE
    )
    travel: identifiable(tuple[ActuatorPosition, ActuatorPosition]) | None = Field(
        None, description="[min, max] output position. [m] or [rad]" + _ID_NOTE
    )


class HingeLimits(_Identified):
    """Transient requirements stated at the control-surface hinge (always rotary).

    Each value may carry its requirement's own identifier: ``max_load: {value: 1.9 kN*m, id: HINGE-LOAD}``.
    """

    max_load: identifiable(Torque) | None = Field(None, description="Largest hinge moment. [N*m]" + _ID_NOTE)
    max_speed: identifiable(quantity(u.ANGULAR_SPEED, gt=0)) | None = Field(
        None, description="Largest deflection rate. [rad/s]" + _ID_NOTE
    )
    max_acceleration: identifiable(quantity(u.ANGULAR_ACCELERATION, gt=0)) | None = Field(
        None, description="Largest deflection acceleration. [rad/s^2]" + _ID_NOTE
    )
    stall_load: identifiable(Torque) | None = Field(
        None, description="Hinge moment held at zero rate. [N*m]" + _ID_NOTE
    )
    travel: identifiable(tuple[Angle, Angle]) | None = Field(
        None, description="[min, max] deflection. [rad]" + _ID_NOTE
    )


class Limits(_Section):
    """Transient limits (rapid degradation, paper section 2), at the hinge and/or at the actuator."""

    hinge: HingeLimits | None = Field(None, description="Limits at the control-surface hinge.")
    actuator: ActuatorLimits | None = Field(None, description="Limits at the actuator output.")


class Motor(_Section):
    """A known or candidate motor and its drive (paper section 2, eq 2-4). Values at the motor shaft."""

    torque_constant: quantity(u.TORQUE_CONSTANT, gt=0) | None = Field(
        None, description="Torque constant K_m (equal to the back-EMF constant in SI). [N*m/A]"
    )
    max_current: quantity(u.CURRENT, gt=0) | None = Field(
        None, description="Current limit I_max of motor and power electronics. [A]"
    )
    rotor_inertia: quantity(u.INERTIA, gt=0) | None = Field(None, description="Rotor inertia J_m. [kg*m^2]")
    max_voltage: quantity(u.VOLTAGE, gt=0) | None = Field(
        None, description="Voltage U_max the power electronics can apply (bus, below breakdown). [V]"
    )
    peak_torque: Torque | None = Field(
        None, description="Transient torque limit T_em,peak (demagnetisation, saturation). [N*m]"
    )
    nominal_torque: Torque | None = Field(None, description="Continuous torque T_em,nom (winding temperature). [N*m]")
    max_speed: quantity(u.ANGULAR_SPEED, gt=0) | None = Field(
        None, description="Speed limit omega_abs,max (bearings, magnet retention). [rad/s]"
    )
    winding_resistance: quantity(u.RESISTANCE, gt=0) | None = Field(
        None, description="Phase-to-phase winding resistance, for Joule losses. [ohm]"
    )
    mass: quantity(u.MASS, gt=0) | None = Field(None, description="Motor mass. [kg]")
    insulation_class: Literal["B", "F", "H"] | None = Field(
        None,
        description="Winding insulation thermal class (IEC 60085: B 130 degC, F 155 degC, H 180 degC); the "
        "winding temperature of the thermal model (a mean) is held to the class less its hot-spot allowance "
        "(IEC 60034-1: 10, 10, 15 K).",
    )
    max_winding_temperature: Temperature | None = Field(
        None, description="Or the largest winding temperature allowed, a winding mean as the thermal model gives. [K]"
    )

    @model_validator(mode="after")
    def _one_temperature_limit(self) -> Self:
        if self.insulation_class is not None and self.max_winding_temperature is not None:
            raise PydanticCustomError("incomplete", "give insulation_class or max_winding_temperature, not both")
        return self


class Transmission(_Section):
    """Screw, reducer and their load limits (paper section 2: rolling and sliding mechanisms)."""

    screw_pitch: quantity(u.SCREW_LEAD, gt=0) | None = Field(
        None, description='Screw lead: output travel per screw revolution, e.g. "5 mm". [m/rev]'
    )
    reducer_ratio: quantity(u.DIMENSIONLESS, ge=1) | None = Field(
        None, description="Reducer ratio N, motor speed over screw (or output) speed. [-]"
    )
    efficiency: quantity(u.FRACTION, gt=0, le=1) | None = Field(None, description="Mechanical efficiency. [-]")
    preload: Force | None = Field(None, description="Screw preload F_pr (paper eq 17); 0 for none. [N]")
    rolling_static_load: PositiveForce | None = Field(
        None, description="Static load rating of the rolling parts (plastic deformation). [N]"
    )
    dynamic_load_rating: PositiveForce | None = Field(
        None,
        description="Basic dynamic load rating C_a of the rolling screw (ISO 3408-5: 10^6 revolutions, 90 % "
        "reliability), against the mission's F_RMC (L / 10^6)^(1/3) under check --deep. [N]",
    )
    buckling_load: PositiveForce | None = Field(None, description="Rod buckling load. [N]")
    rod_end_area: quantity(u.AREA, gt=0) | None = Field(
        None, description="Projected bearing area of the rod end. [m^2]"
    )
    rod_end_max_pressure: quantity(u.PRESSURE, gt=0) | None = Field(
        None, description="Rod-end contact pressure limit (plastic deformation), with rod_end_area. [Pa]"
    )

    @model_validator(mode="after")
    def _rod_end_pair(self) -> Self:
        if (self.rod_end_area is None) != (self.rod_end_max_pressure is None):
            raise PydanticCustomError(
                "incomplete", "give rod_end_area and rod_end_max_pressure together (the pressure is F / area)"
            )
        return self


Fixity = Literal["fixed-free", "pinned-pinned", "fixed-pinned", "fixed-fixed"]


class Screw(_Section):
    """The rolling screw's geometry and material (paper section 2, rolling mechanism): whirling, d·n, buckling.

    Without it the document still asks the supplier for the screw speed and the column load the
    actuator's requirements need (the speed through ``transmission.screw_pitch``); with it, emaspec
    computes the critical speed and the buckling load and checks them (EMA-CMP-001 to -003).
    """

    root_diameter: quantity(u.LENGTH, gt=0) | None = Field(
        None, description="Root (core) diameter d_r of the screw shaft, for its bending stiffness. [m]"
    )
    free_length: quantity(u.LENGTH, gt=0) | None = Field(
        None,
        description="Unsupported length L between the screw's bearing and the nut at the longest extension "
        "(the whirling span and the buckling column). [m]",
    )
    end_fixity: Fixity | None = Field(
        None,
        description="The screw's supports for its whirling speed (catalogue mounting): fixed-free, pinned-pinned, "
        "fixed-pinned or fixed-fixed.",
    )
    column_fixity: Fixity | None = Field(
        None, description="The column's end conditions for buckling; default end_fixity (rod ends: pinned-pinned)."
    )
    youngs_modulus: quantity(u.PRESSURE, gt=0) = Field(
        206e9, description="Young's modulus E of the screw; default 206 GPa, the catalogues' steel. [Pa]"
    )
    density: quantity(u.DENSITY, gt=0) = Field(
        7850.0, description="Density rho of the screw; default 7850 kg/m^3, steel. [kg/m^3]"
    )
    yield_strength: quantity(u.PRESSURE, gt=0) | None = Field(
        None,
        description="Yield strength sigma_y of the screw, for Johnson's short-column formula; without it, "
        "Euler's alone (said so in the document). [Pa]",
    )
    speed_factor: quantity(u.FRACTION, gt=0, le=1) = Field(
        0.8, description="Share of the critical speed the screw may reach; catalogues: 80 %. [-]"
    )
    buckling_safety_factor: quantity(u.DIMENSIONLESS, ge=1) = Field(
        2.0, description="Factor on the transient compressive load against buckling; catalogues: 2. [-]"
    )
    nominal_diameter: quantity(u.LENGTH, gt=0) | None = Field(
        None, description="Nominal (ball or roller pitch-circle) diameter d_0 of the nut, for its d·n. [m]"
    )
    max_dn: quantity(u.DN_PRODUCT, gt=0) | None = Field(
        None,
        description='The nut\'s d·n limit (recirculation), as catalogues write it: "160000 mm*rpm". [m*rad/s]',
    )

    @model_validator(mode="after")
    def _geometry_together(self) -> Self:
        whirl = (self.root_diameter, self.free_length, self.end_fixity)
        if any(v is not None for v in whirl) and any(v is None for v in whirl):
            raise PydanticCustomError(
                "incomplete", "give root_diameter, free_length and end_fixity together (the whirling span)"
            )
        if self.max_dn is not None and self.nominal_diameter is None:
            raise PydanticCustomError("incomplete", "max_dn is a limit on d_0 n: give nominal_diameter too")
        if (
            self.root_diameter is not None
            and self.nominal_diameter is not None
            and self.root_diameter >= self.nominal_diameter
        ):
            raise PydanticCustomError("incomplete", "root_diameter must be under nominal_diameter (the thread's depth)")
        return self


class RodEnd(_Section):
    """The rod end, a spherical plain bearing (ISO 12240-1): friction, its flexural torque, transient heating.

    With the transient load, the friction torque mu F d_k / 2 is the flexural torque on the housing
    (EMA-CMP-004 adds it to the housing stress); the friction energy of the most severe transient
    heats the bearing (EMA-CMP-005).
    """

    ball_diameter: quantity(u.LENGTH, gt=0) | None = Field(None, description="Ball (sphere) diameter d_k. [m]")
    friction_coefficient: quantity(u.DIMENSIONLESS, gt=0, le=1) | None = Field(
        None, description="Sliding friction coefficient mu of the liner (e.g. 0.05-0.2 for PTFE liners). [-]"
    )
    transient_swing: quantity(u.ANGLE, gt=0) | None = Field(
        None,
        description="Rotation of the rod end over the most severe transient (under the transient load); default "
        "the span of the kinematics' hinge range (a full-stroke swing). [rad]",
    )
    heat_capacity: quantity(u.THERMAL_CAPACITY, gt=0) | None = Field(
        None, description="Thermal capacity of the ball and its race heated by the friction energy. [J/K]"
    )
    max_temperature: quantity(u.TEMPERATURE, gt=0) | None = Field(
        None, description="Largest liner temperature allowed (the liner's rating), with heat_capacity. [K]"
    )
    ambient_temperature: quantity(u.TEMPERATURE, gt=0) | None = Field(
        None, description="Temperature the transient starts from; default thermal.ambient_temperature. [K]"
    )
    wear_rate: quantity(u.WEAR_RATE, gt=0) | None = Field(
        None,
        description="Specific wear rate k of the liner (Archard: worn depth h = k p s), e.g. 1e-15 m^3/(N*m) "
        "for a PTFE fabric liner. [m^2/N]",
    )
    wear_allowance: quantity(u.LENGTH, gt=0) | None = Field(
        None, description="Free play the rod end may gain by wear over the life (its worn depth). [m]"
    )

    @model_validator(mode="after")
    def _pairs(self) -> Self:
        if (self.ball_diameter is None) != (self.friction_coefficient is None):
            raise PydanticCustomError(
                "incomplete", "give ball_diameter and friction_coefficient together (M = mu F d_k / 2)"
            )
        if (self.heat_capacity is None) != (self.max_temperature is None):
            raise PydanticCustomError(
                "incomplete", "give heat_capacity and max_temperature together (the transient heating)"
            )
        if self.heat_capacity is not None and self.ball_diameter is None:
            raise PydanticCustomError(
                "incomplete", "the transient heating takes the friction: give ball_diameter and friction_coefficient"
            )
        return self


class Housing(_Section):
    """The housing (static structure) in its most loaded section: yield under the transient load, fatigue.

    The stress F / A + M / Z carries the transient load and the rod end's flexural torque
    (EMA-CMP-006); the rainflow counts of the mission's load through a Basquin S-N curve, summed
    by Palmgren-Miner, give the fatigue damage over the life (EMA-CMP-007, check --deep).
    """

    section_area: quantity(u.AREA, gt=0) | None = Field(None, description="Area A of the most loaded section. [m^2]")
    section_modulus: quantity(u.SECTION_MODULUS, gt=0) | None = Field(
        None, description="Elastic section modulus Z = I / c of that section, for the flexural torque. [m^3]"
    )
    yield_strength: quantity(u.PRESSURE, gt=0) | None = Field(
        None, description="Yield strength of the housing's material. [Pa]"
    )
    safety_factor: quantity(u.DIMENSIONLESS, ge=1) = Field(
        1.0,
        description="Factor on the stress against yield; default 1: no permanent deformation at limit load "
        "(CS 25.305(a)). [-]",
    )
    sn_range: quantity(u.PRESSURE, gt=0) | None = Field(
        None, description="Basquin S-N curve: the stress range S_ref of its reference point. [Pa]"
    )
    sn_cycles: quantity(u.DIMENSIONLESS, gt=0) | None = Field(
        None, description="Cycles N_ref to failure at sn_range. [-]"
    )
    sn_slope: quantity(u.DIMENSIONLESS, gt=0) = Field(
        5.0, description="Slope m of the S-N curve, N = N_ref (S_ref / S)^m; default 5 (EN 1993-1-9 above 5e6). [-]"
    )
    max_damage: quantity(u.DIMENSIONLESS, gt=0, le=1) = Field(
        1.0, description="Largest Palmgren-Miner damage allowed over the life; default 1. [-]"
    )

    @model_validator(mode="after")
    def _together(self) -> Self:
        if (self.sn_range is None) != (self.sn_cycles is None):
            raise PydanticCustomError("incomplete", "give sn_range and sn_cycles together (the S-N reference point)")
        if self.yield_strength is not None and self.section_area is None:
            raise PydanticCustomError("incomplete", "the stress against yield_strength takes section_area")
        if self.sn_range is not None and self.section_area is None:
            raise PydanticCustomError("incomplete", "the stress ranges of the S-N curve take section_area")
        return self


class PowerElectronics(_Section):
    """The power modules (paper section 2): breakdown voltage, current rating, switching frequency.

    Against the DC bus with its overshoot (EMA-CMP-008), the peak phase current the motor torque
    needs (paper eq 2; EMA-CMP-009) and the electrical frequency at the maximum speed (EMA-CMP-010).
    """

    bus_voltage: quantity(u.VOLTAGE, gt=0) | None = Field(
        None, description="DC-bus voltage U_bus; default motor.max_voltage. [V]"
    )
    bus_overshoot: quantity(u.FRACTION, ge=0, le=1) = Field(
        0.0, description="Overshoot of the bus (commutation spikes, regeneration), a share of U_bus. [-]"
    )
    breakdown_voltage: quantity(u.VOLTAGE, gt=0) | None = Field(
        None, description="Blocking (breakdown) voltage of the modules, V_CES or V_DSS. [V]"
    )
    current_rating: quantity(u.CURRENT, gt=0) | None = Field(
        None, description="The modules' peak (repetitive) current rating. [A]"
    )
    switching_frequency: quantity(u.FREQUENCY, gt=0) | None = Field(
        None, description="PWM switching frequency f_sw. [Hz]"
    )
    pole_pairs: whole(gt=0, le=100) | None = Field(None, description="Pole pairs p of the motor. [-]")
    min_frequency_ratio: quantity(u.DIMENSIONLESS, ge=1) = Field(
        10.0,
        description="Least f_sw / f_e at the maximum speed (pulses per electrical period); default 10. [-]",
    )
    threshold_voltage: quantity(u.VOLTAGE, ge=0) | None = Field(
        None, description="Conduction threshold V_0 of a switch (V_CE0 or diode drop), for its losses. [V]"
    )
    on_resistance: quantity(u.RESISTANCE, gt=0) | None = Field(
        None, description="Conduction slope resistance r of a switch, for its losses V_0 I + r I^2. [ohm]"
    )
    switching_energy: quantity(u.ENERGY, gt=0) | None = Field(
        None,
        description="E_on + E_off of a switch at current_rating, taken linear in the current: switching losses "
        "f_sw E_sw I / I_rated. [J]",
    )
    foster_resistances: list[quantity(u.THERMAL_RESISTANCE, gt=0)] | None = Field(
        None, min_length=1, max_length=10, description="Foster network of the module, junction to coolant: R_i. [K/W]"
    )
    foster_time_constants: list[quantity(u.TIME, gt=0)] | None = Field(
        None, min_length=1, max_length=10, description="The Foster cells' tau_i, one per R_i. [s]"
    )
    coolant_temperature: quantity(u.TEMPERATURE, gt=0) | None = Field(
        None, description="Temperature of the module's heat sink; default thermal.ambient_temperature. [K]"
    )
    heating_time: quantity(u.TIME, gt=0) | None = Field(
        None,
        description="Heating time t_on of the single-pulse estimate (a reduced document without the junction "
        "history); default half the period of the equivalent sine. The streamed history takes each cycle's own. [s]",
    )
    lifetime_model: Literal["CIPS2008", "LESIT", "CoffinManson"] = Field(
        "CIPS2008",
        description="Power-cycling lifetime: CIPS 2008 (Bayerer et al.: dT_j, T_j,min, t_on), LESIT (Held et al. "
        "1997: dT_j, T_j,mean) or Coffin-Manson (N_f = A dT_j^-n: coffin_manson_coefficient, _exponent).",
    )
    coffin_manson_coefficient: quantity(u.DIMENSIONLESS, gt=0) | None = Field(
        None, description="Coffin-Manson A: the cycles to failure at a swing of 1 K, N_f = A dT_j^-n. [-]"
    )
    coffin_manson_exponent: quantity(u.DIMENSIONLESS, gt=0) | None = Field(
        None, description="Coffin-Manson exponent n of N_f = A dT_j^-n (dT_j in K). [-]"
    )
    max_damage: quantity(u.DIMENSIONLESS, gt=0, le=1) = Field(
        1.0, description="Largest Palmgren-Miner damage of the junction cycles over the life; default 1. [-]"
    )

    @model_validator(mode="after")
    def _network(self) -> Self:
        r, tau = self.foster_resistances, self.foster_time_constants
        if (r is None) != (tau is None) or (r is not None and len(r) != len(tau)):
            raise PydanticCustomError(
                "incomplete", "give foster_resistances and foster_time_constants together, one tau_i per R_i"
            )
        if r is not None and self.threshold_voltage is None and self.on_resistance is None:
            raise PydanticCustomError(
                "incomplete", "the junction temperature takes the losses: give threshold_voltage or on_resistance"
            )
        cm = (self.coffin_manson_coefficient, self.coffin_manson_exponent)
        if self.lifetime_model == "CoffinManson" and None in cm:
            raise PydanticCustomError(
                "incomplete", "lifetime_model CoffinManson takes coffin_manson_coefficient and coffin_manson_exponent"
            )
        if self.switching_energy is not None and (self.current_rating is None or self.switching_frequency is None):
            raise PydanticCustomError(
                "incomplete",
                "switching_energy is at current_rating and f_sw: give current_rating and switching_frequency",
            )
        return self


class Thermal(_Section):
    """Motor thermal filter of the squared load (paper section 4.6, eq 21-22)."""

    model: Literal["one_body", "two_body"] = Field(description="One-body (eq 21) or two-body (eq 22) model.")
    time_constant: Duration | None = Field(
        None, description="tau_th = R_th*C_th (one body) or (R1+R2)(C1+C2) (two bodies); typically 10-20 min. [s]"
    )
    k_R: Ratio | None = Field(None, description="R_th1/R_th2, two-body model. [-]")
    k_C: Ratio | None = Field(None, description="C_th1/C_th2, two-body model. [-]")
    R1: quantity(u.THERMAL_RESISTANCE, gt=0) | None = Field(None, description="Copper-iron resistance R_th1. [K/W]")
    R2: quantity(u.THERMAL_RESISTANCE, gt=0) | None = Field(None, description="Iron-air resistance R_th2. [K/W]")
    C1: quantity(u.THERMAL_CAPACITY, gt=0) | None = Field(None, description="Copper capacity C_th1. [J/K]")
    C2: quantity(u.THERMAL_CAPACITY, gt=0) | None = Field(None, description="Iron capacity C_th2. [J/K]")
    rest_time: NonNegativeDuration | None = Field(None, description="On-ground rest added after each flight. [s]")
    rest_share: Share | None = Field(
        None, description="Rest added after each flight as a share of its duration; the paper uses 50 %. [-]"
    )
    ambient_temperature: Temperature | None = Field(
        None, description="Temperature the motor's heat goes to (air or structure), for the winding temperature. [K]"
    )
    resistance: quantity(u.THERMAL_RESISTANCE, gt=0) | None = Field(
        None,
        description="R_th, winding to ambient (one body: R_th; two bodies: R_th1 + R_th2), for the winding "
        "temperature; with R1 and R2 given it is their sum. [K/W]",
    )
    start: Literal["cold", "periodic"] | None = Field(
        None,
        description="Start each flight cold, or from the periodic state of repeated flights with their rest; "
        "default periodic when rest_time or rest_share is stated (a rest only matters between flights), else cold.",
    )
    transient_duration: quantity(u.TIME, gt=0, le=MAX_STEP_DURATION) | None = Field(
        None,
        description="Duration of the most severe transient: the transient maximum load driven from rest at the "
        "ambient temperature, for the coil's transient temperature against its insulation (EMA-CMP-013). [s]",
    )

    @model_validator(mode="after")
    def _parameters_complete(self) -> Self:
        two_rc = (self.R1, self.R2, self.C1, self.C2)
        if self.model == "one_body":
            extra = [n for n in ("k_R", "k_C", "R1", "R2", "C1", "C2") if getattr(self, n) is not None]
            if self.time_constant is None or extra:
                raise PydanticCustomError(
                    "incomplete",
                    "the one-body model takes time_constant alone{extra}",
                    {"extra": f" (remove {', '.join(extra)})" if extra else ""},
                )
        elif not (
            (self.time_constant is not None and self.k_R is not None and self.k_C is not None and two_rc == (None,) * 4)
            or (None not in two_rc and self.time_constant is None and self.k_R is None and self.k_C is None)
        ):
            raise PydanticCustomError(
                "incomplete", "the two-body model takes either time_constant, k_R and k_C, or R1, R2, C1 and C2"
            )
        if self.resistance is not None and self.R1 is not None:
            raise PydanticCustomError("incomplete", "give resistance or R1 and R2 (resistance = R1 + R2), not both")
        if self.rest_time is not None and self.rest_share is not None:
            raise PydanticCustomError("incomplete", "give rest_time or rest_share, not both")
        return self


class Exponents(_Section):
    """Exponents of a damage integral Q = integral of |F|^j |V|^k dt (paper eq 17-18)."""

    j: quantity(u.DIMENSIONLESS, gt=0) = Field(description="Load exponent j. [-]")
    k: quantity(u.DIMENSIONLESS, gt=0) = Field(description="Speed exponent k. [-]")


class Endurance(_Identified):
    """Life and the damage laws it is counted with (paper section 4.4)."""

    life_flights: identifiable(whole(gt=0)) | None = Field(None, description="Life in flights. [-]" + _ID_NOTE)
    life_hours: identifiable(Duration) | None = Field(None, description="Life in operating time. [s]" + _ID_NOTE)
    flight_duration: Duration | None = Field(None, description="Duration of a typical flight. [s]")
    fatigue: Exponents = Field(
        default_factory=lambda: Exponents(j=3, k=1), description="Rolling fatigue exponents; paper: j = 3, k = 1."
    )
    wear: Exponents = Field(
        default_factory=lambda: Exponents(j=1, k=1), description="Wear exponents; paper: j = 1, k = 1."
    )


Length = quantity(u.LENGTH)
PositiveLength = quantity(u.LENGTH, gt=0)


class ThreeBar(_Section):
    """Linear 3-bar mechanism (paper fig 15), hinge axis C at the origin, x forward, y up.

    Give the pivot as coordinates (``arm_angle``, ``actuator_pivot``) or by the paper's
    parameters (``initial_length`` L_i, ``initial_angle`` beta_i, paper eq 13-16).
    """

    hinge_range: tuple[Angle, Angle] = Field(description="[min, max] surface deflection beta. [rad]")
    arm: PositiveLength = Field(description="R = |CB|, hinge axis to rod end. [m]")
    arm_angle: Angle | None = Field(
        None, description="Direction of CB at zero deflection from the x axis; CB turns with +beta. [rad]"
    )
    actuator_pivot: tuple[Length, Length] | None = Field(
        None, description="A, the airframe attachment point [x, y]. [m]"
    )
    initial_length: PositiveLength | None = Field(
        None, description="Paper's L_i: actuator length at zero deflection. [m]"
    )
    initial_angle: Angle | None = Field(
        None, description="Paper's beta_i: angle between actuator and arm at zero deflection. [rad]"
    )

    @model_validator(mode="after")
    def _one_form(self) -> Self:
        cartesian = self.arm_angle is not None and self.actuator_pivot is not None
        paper = self.initial_length is not None and self.initial_angle is not None
        partial = any(
            v is not None for v in (self.arm_angle, self.actuator_pivot, self.initial_length, self.initial_angle)
        )
        if cartesian == paper or (cartesian and self.initial_length is not None) or not partial:
            raise PydanticCustomError(
                "incomplete",
                "give either arm_angle and actuator_pivot, or the paper's initial_length and initial_angle",
            )
        return self


class FourBar(_Section):
    """Rotary actuator on a 4-bar mechanism (Freudenstein); the crank is the actuator, the rocker the surface."""

    hinge_range: tuple[Angle, Angle] = Field(description="[min, max] surface deflection beta. [rad]")
    crank: PositiveLength = Field(description="a: actuator crank, from its axis O2. [m]")
    coupler: PositiveLength = Field(description="b: coupler link. [m]")
    rocker: PositiveLength = Field(description="c: surface horn, from the hinge axis O4. [m]")
    ground: PositiveLength = Field(description="d: distance O2 O4. [m]")
    crank_angle: Angle = Field(description="Crank angle from the line O2 -> O4 at zero deflection. [rad]")
    branch: Literal["open", "crossed"] = Field("open", description="Which of the two assemblies.")


class FixedRatio(_Section):
    """A rotary actuator driving the hinge through a fixed ratio (1 for direct drive)."""

    ratio: Ratio = Field(description="Actuator angle over hinge angle. [-]")
    hinge_range: tuple[Angle, Angle] | None = Field(
        None, description="[min, max] surface deflection; default limits.hinge.travel. [rad]"
    )


class Kinematics(_Section):
    """How the actuator output moves the surface (paper section 4.3). Give one mechanism."""

    three_bar: ThreeBar | None = Field(None, description="Linear actuator on a 3-bar mechanism.")
    four_bar: FourBar | None = Field(None, description="Rotary actuator on a 4-bar mechanism.")
    fixed_ratio: FixedRatio | None = Field(None, description="Rotary actuator at a fixed ratio.")
    min_transmission_angle: quantity(u.ANGLE, ge=0, le=1.5707963267948966) = Field(
        0.5235987755982988, description="Warn under this transmission angle; default 30 deg. [rad]"
    )
    simplified_tolerance: Share = Field(
        0.05, description="Warn where the simplified ratio (eq 15-16) errs by more than this share; default 5 %. [-]"
    )

    @model_validator(mode="after")
    def _one_mechanism(self) -> Self:
        given = [n for n in ("three_bar", "four_bar", "fixed_ratio") if getattr(self, n) is not None]
        if len(given) != 1:
            raise PydanticCustomError(
                "incomplete",
                "give exactly one mechanism: three_bar, four_bar or fixed_ratio (got {n})",
                {"n": len(given)},
            )
        return self

    @property
    def mechanism(self) -> str:
        return next(n for n in ("three_bar", "four_bar", "fixed_ratio") if getattr(self, n) is not None)


class LoadPhase(_Section):
    """Hinge-moment coefficients of one flight phase: T = q (k_c + k_alpha alpha + k_beta beta) (paper eq 12)."""

    name: Identifier = Field(description="Flight phase name, as in the profiles' phase labels.")
    k_c: quantity(u.HINGE_COEFFICIENT) = Field(description="Constant term. [N*m/Pa]")
    k_alpha: quantity(u.HINGE_COEFFICIENT) = Field(description="Per wing angle of attack. [N*m/(Pa*rad)]")
    k_beta: quantity(u.HINGE_COEFFICIENT) | None = Field(
        None, description="Per surface deflection, constant. [N*m/(Pa*rad)]"
    )
    k_beta_table: list[tuple[quantity(u.PRESSURE, gt=0), quantity(u.HINGE_COEFFICIENT)]] | None = Field(
        None,
        min_length=2,
        description="k_beta = f(q) (paper fig 12) as [q, k_beta] pairs, q increasing; instead of k_beta. "
        "[Pa], [N*m/(Pa*rad)]",
    )

    @model_validator(mode="after")
    def _one_k_beta(self) -> Self:
        if (self.k_beta is None) == (self.k_beta_table is None):
            raise PydanticCustomError("incomplete", "give k_beta or k_beta_table (not both)")
        return self


class Load(_Section):
    """Hinge load model (paper section 4.2)."""

    phases: list[LoadPhase] = Field(min_length=1, description="Coefficients per flight phase.")


class Columns(_Section):
    """Which column of the file holds what."""

    time: str = Field(description="Time column. [s after units]")
    position: str = Field(description="Position: surface deflection (at the hinge) or actuator output.")
    load: str = Field(description="Load: hinge moment (at the hinge) or actuator force or torque.")
    q: str | None = Field(None, description="Dynamic pressure, for the load model.")
    alpha: str | None = Field(None, description="Wing angle of attack, for the load model.")
    phase: str | None = Field(None, description="Flight-phase label, as named in load.phases.")


class ColumnUnits(_Section):
    """The unit of each column, as a unit expression ("s", "deg", "mm", "kN", "N*m", "kPa"); SI by default."""

    time: str = Field("s", description="Unit of the time column.")
    position: str | None = Field(None, description="Unit of the position column; default m or rad.")
    load: str | None = Field(None, description="Unit of the load column; default N or N*m.")
    q: str = Field("Pa", description="Unit of the dynamic-pressure column.")
    alpha: str = Field("rad", description="Unit of the angle-of-attack column.")


class Adaptation(_Section):
    """How a profile is adapted to the spec before it is analysed (paper 4.1, 4.2)."""

    dynamics: bool = Field(
        True, description="Filter the position through the spec's saturated second-order model (fig 7)."
    )
    load_model: bool = Field(
        False, description="Recompute the hinge moment with load.phases (eq 12) from q, alpha and the position."
    )


DataName = Annotated[str, StringConstraints(min_length=1, max_length=4096)]
# the readers' defaults (emaspec.profile.readers.base; the spec imports nothing above it, a test
# keeps the two equal)
JITTER = 0.2


class FlightFile(_Section):
    """One flight of a profile that names several (a fleet, a test campaign): one file, or its segments."""

    file: str | None = Field(
        None, min_length=1, max_length=4096, description="Data file or glob pattern, from the spec's folder."
    )
    segments: list[DataName] | None = Field(
        None,
        min_length=1,
        description="Or the files of this one flight, joined in order into one record (names or glob patterns, "
        "a pattern's matches in name order).",
    )
    count: whole(gt=0) | None = Field(
        None, description="Its occurrences over the life; default the profile's count. [-]"
    )

    @model_validator(mode="after")
    def _file_or_segments(self) -> Self:
        if (self.file is None) == (self.segments is None):
            raise PydanticCustomError("incomplete", "give file or segments (the files of one flight), not both")
        return self


class Multirate(_Section):
    """Channels sampled on a clock of their own: each names the time column its samples go with.

    A channel's own time column (its cells empty below its last sample in a table, or a dataset
    of its own length), or the record's time column itself for a channel left empty between its
    samples (NaN, a null, an empty cell). Channels that name the same time column are sampled
    together. Each clock is checked as a record is (duplicates, jitter, gaps), and its channels
    are interpolated linearly onto the record's grid (columns.time's samples, or resample's),
    a phase label held until the next.
    """

    position: str | None = Field(None, min_length=1, description="Time column of the position's samples.")
    load: str | None = Field(None, min_length=1, description="Time column of the load's samples.")
    q: str | None = Field(None, min_length=1, description="Time column of the dynamic pressure's samples.")
    alpha: str | None = Field(None, min_length=1, description="Time column of the angle of attack's samples.")
    phase: str | None = Field(None, min_length=1, description="Time column of the phase labels (events: each holds).")


def _flight_files(value: Any) -> Any:
    return [{"file": v} if isinstance(v, str) else v for v in value] if isinstance(value, list) else value


def _plain_number(value: Any) -> Any:
    """A number as written (in a column's own unit): never a boolean or a string."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise PydanticCustomError(
            "number_type",
            "must be a number in the column's own unit (as units says), got {shown}",
            {"shown": _shown_value(value)},
        )
    return value


_Tolerance = Annotated[float, Field(ge=0, allow_inf_nan=False), BeforeValidator(_plain_number)] | None


class DuplicateTolerance(_Section):
    """How far a repeated sample's values may differ and drop-exact still drop it: absolute per column (in the
    column's own unit, as ``units`` says) or relative to the column's range (max - min of its values so far)."""

    relative: Share | None = Field(None, description="A share of the column's range so far, every column. [-]")
    position: _Tolerance = Field(None, description="Position column. [unit of the column]")
    load: _Tolerance = Field(None, description="Load column. [unit of the column]")
    q: _Tolerance = Field(None, description="Dynamic-pressure column. [unit of the column]")
    alpha: _Tolerance = Field(None, description="Angle-of-attack column. [unit of the column]")

    @model_validator(mode="after")
    def _one_form(self) -> Self:
        given = [k for k in ("position", "load", "q", "alpha") if getattr(self, k) is not None]
        if self.relative is not None and given:
            raise PydanticCustomError(
                "conflict", "give relative (every column) or absolute values per column, not both"
            )
        if self.relative is None and not given:
            raise PydanticCustomError("incomplete", "give relative, or a value for position, load, q or alpha")
        return self


class ProfileRef(_Section):
    """A recorded or simulated mission profile kept by the aircraft maker: one file, or many flights."""

    id: Identifier = Field(description="Profile identifier.")
    file: str | None = Field(
        None,
        min_length=1,
        max_length=4096,
        description="Data file, relative to the spec's folder (CSV, Parquet, MAT, HDF5); a glob pattern "
        "(flights/*.parquet) names several flights.",
    )
    files: Annotated[list[FlightFile], BeforeValidator(_flight_files)] | None = Field(
        None,
        min_length=1,
        description="Several flights instead of one file: names or glob patterns, or {file, count} each.",
    )
    count: whole(gt=0) | None = Field(
        None,
        description="How many times the profile (each of its files) occurs over the life, e.g. flights. [-]",
    )
    description: str | None = Field(None, description="What the profile records.")
    at: Literal["hinge", "actuator"] = Field("hinge", description="Frame of the position and load columns.")
    columns: Columns | None = Field(None, description="Column mapping; default time, position, load.")
    units: ColumnUnits = Field(default_factory=ColumnUnits, description="Units of the columns.")
    resample: quantity(u.TIME, gt=0) | None = Field(
        None,
        description="Interpolate every channel onto a uniform grid of this step (a record sampled at several "
        "rates, or with holes up to max_gap); without it, the record must be uniformly sampled. At least 10 us "
        "(100 kHz) and 1/100 of the record's finest step. [s]",
    )
    max_gap: quantity(u.TIME, gt=0) | None = Field(
        None,
        description="With resample: the longest step between samples interpolated across; default 50 ms (half "
        "the period of the paper's fastest position loop, 10 Hz), or 1.5 times a clock's own step where longer. [s]",
    )
    jitter: Share = Field(
        JITTER,
        description="Without resample: the largest deviation of a sample step from the record's step (the mean of "
        "its first 65 536 steps), as a share of it, still read as uniform sampling; default 20 %: twice what 9 "
        "significant digits leave on a 10 h record at 1 kHz. The measured jitter is in the reduced document. [-]",
    )
    duplicates: Literal["drop-exact", "keep-first", "keep-last", "error"] = Field(
        "drop-exact",
        description="A sample at the time of the one before (blocks written one after another repeat the joint "
        "one): drop-exact drops it when it repeats every value (within duplicate_tolerance; counted in the reduced "
        "document) and refuses it otherwise; keep-first and keep-last keep the first or the last sample at that "
        "time whatever the values (pandas' words; the largest difference dropped is in the reduced document); "
        "error refuses every repeated time.",
    )
    duplicate_tolerance: DuplicateTolerance | None = Field(
        None,
        description="With drop-exact: how far a repeated sample's values may differ from the one before and still "
        "be dropped as the same (a block written from its formula ends on -4.08e-15 m where the next begins on 0).",
    )
    multirate: Multirate | None = Field(
        None, description="Channels sampled on a clock of their own, interpolated onto the record's grid."
    )
    segments: list[DataName] | None = Field(
        None,
        min_length=1,
        description="One flight recorded in several files, joined in order into one record, its joints checked "
        "(names or glob patterns, a pattern's matches in name order); instead of file. Not files: those are "
        "flights of their own.",
    )
    adapt: Adaptation = Field(default_factory=Adaptation, description="Dynamic and load adaptation.")

    @model_validator(mode="after")
    def _files_and_counts(self) -> Self:
        given = [name for name in ("file", "files", "segments") if getattr(self, name) is not None]
        if len(given) != 1:
            raise PydanticCustomError(
                "incomplete", "give one of file, files (flights of their own) or segments (the files of one flight)"
            )
        if self.count is None and (self.files is None or any(f.count is None for f in self.files)):
            raise PydanticCustomError(
                "incomplete", "give count (how many times it occurs over the life), or a count for every file"
            )
        return self

    @model_validator(mode="after")
    def _sampling(self) -> Self:
        tol = self.duplicate_tolerance
        mapped = {k for k, v in (self.columns.model_dump() if self.columns else {}).items() if v is not None}
        mapped |= {"time", "position", "load"}
        for role in ("q", "alpha"):
            if tol is not None and getattr(tol, role) is not None and role not in mapped:
                raise PydanticCustomError(
                    "incomplete", "duplicate_tolerance.{role} is a column's: columns maps no {role}", {"role": role}
                )
        if self.duplicate_tolerance is not None and self.duplicates != "drop-exact":
            raise PydanticCustomError(
                "conflict",
                "duplicate_tolerance is how far drop-exact's repeats may differ; {policy} keeps one sample whatever "
                "the values",
                {"policy": self.duplicates},
            )
        if self.max_gap is not None and self.resample is None:
            raise PydanticCustomError(
                "incomplete", "max_gap is the longest hole resample interpolates across: give resample too"
            )
        if "jitter" in self.model_fields_set and self.resample is not None:
            raise PydanticCustomError(
                "conflict", "jitter bounds the steps of a record read as it is; with resample, max_gap bounds them"
            )
        if self.multirate is not None:
            mapped = {k for k, v in (self.columns.model_dump() if self.columns else {}).items() if v is not None}
            mapped |= {"time", "position", "load"}
            for role, time in self.multirate.model_dump().items():
                if time is not None and role not in mapped:
                    raise PydanticCustomError(
                        "incomplete", "multirate.{role} names a time column, but columns maps no {role}", {"role": role}
                    )
        return self


MAX_RAINFLOW_BINS = 1024  # emaspec.physics.rainflow.MAX_BINS: a matrix of 1024 x 1024 cells (8 MB)
MAX_EQUIVALENT_LOADS = 16  # Wöhler exponents a document lists (a bench asks for three or four)
Exponent = quantity(u.DIMENSIONLESS, gt=0, le=100)


def _even_bins(value: Any) -> Any:
    if isinstance(value, int) and not isinstance(value, bool) and value % 2:
        raise PydanticCustomError(
            "odd_bins", "must be even (as many mean bins either side of zero as range bins), got {n}", {"n": value}
        )
    return value


class _CycleBins(_Section):
    """How a rainflow count is binned: ``bins`` range bins of one width, and as many mean bins centred on zero."""

    bins: Annotated[whole(ge=4, le=MAX_RAINFLOW_BINS), BeforeValidator(_even_bins)] = Field(
        32,
        description="Range bins, and as many mean bins centred on zero (even, 4 to 1024); default 32. [-]",
    )


class LoadBins(_CycleBins):
    """The bins of the rainflow count of the actuator load."""

    width: ActuatorLoad | None = Field(
        None,
        description="Bin width: range edges k width, mean edges (k - bins/2) width, the same for every flight; a "
        "larger range goes to the last bin. Default: the least power of two (SI) holding every cycle. [N or N*m]",
    )


class StrokeBins(_CycleBins):
    """The bins of the rainflow count of the actuator position."""

    width: motion_quantity(u.LENGTH, u.ANGLE, "actuator", gt=0) | None = Field(
        None,
        description="Bin width: range edges k width, mean edges (k - bins/2) width, the same for every flight; a "
        "larger range goes to the last bin. Default: the least power of two (SI) holding every cycle. [m or rad]",
    )


class CycleBinning(_Section):
    """The rainflow counts' bins, per quantity."""

    load: LoadBins = Field(default_factory=LoadBins, description="Bins of the load count.")
    stroke: StrokeBins = Field(default_factory=StrokeBins, description="Bins of the stroke count.")


class EquivalentLoad(_Section):
    """A damage-equivalent load asked for: L_eq = (sum n_i S_i^m / N_ref)^(1/m), S_i the load ranges."""

    exponent: Exponent = Field(description="Wöhler exponent m of the S-N curve the load is equivalent on. [-]")
    cycles: whole(gt=0) = Field(description="Reference cycles N_ref the equivalent range is applied. [-]")


class SNCurve(_Section):
    """An S-N curve of the actuator load range: N = N_k (S / S_k)^(-m) above the knee, (S / S_k)^(-m2) below."""

    exponent: Exponent = Field(description="Slope m above the knee (Basquin exponent). [-]")
    knee_range: ActuatorLoad = Field(description="Load range S_k of the knee. [N or N*m]")
    knee_cycles: whole(gt=0) = Field(description="Cycles N_k to failure at the knee range. [-]")
    exponent_below: Exponent | None = Field(
        None, description="Slope m2 below the knee (e.g. Haibach's 2 m - 1); default m, one slope. [-]"
    )


class Equivalents(_Section):
    """The equivalent simplified profiles the reduction gives (paper 4.4.2, 4.6.2)."""

    damage_share: Share = Field(
        0.9,
        description="Share of the mission's damage held by the band over the stroke the equivalent sine is fitted "
        "to (the narrowest holding it). emaspec's default, not the paper's (4.4.2 gives none): a sine's damage is "
        "uniform over its stroke (k = 1), so its band of any share s is s A either side and A does not depend on s "
        "for a sine-like mission; 90 % leaves out the sparse tails of a record that would widen a 100 % band. [-]",
    )
    sine_frequency: quantity(u.FREQUENCY, gt=0) = Field(
        0.45, description="Frequency of the equivalent sine; paper 0.45 Hz. [Hz]"
    )
    sine_load_share: Share = Field(0.5, description="Load of the equivalent sine as a share of F_max; paper 50 %. [-]")
    step_phase: str | None = Field(
        "cruise", description="Flight phase whose duration the equivalent thermal step lasts; paper: the cruise."
    )
    step_duration: (
        quantity(u.TIME, ge=0, le=MAX_STEP_DURATION, hint="; a stall step longer than 10 days is no bench test") | None
    ) = Field(None, description="Or a stated step duration, at most 10 days. [s]")
    time_interval: Duration = Field(60.0, description="Length of the time intervals of the damage integrals. [s]")
    stroke_bins: whole(ge=4, le=2000) = Field(100, description="Bins of the damage distribution over the stroke. [-]")
    thermal_model: Literal["spec", "envelope"] = Field(
        "spec",
        description="Model the equivalent stall step is computed with: the spec's own (thermal), or the "
        "envelope, the worst over the paper's ranges (fig 22); without a thermal section, the envelope.",
    )
    rainflow: CycleBinning = Field(
        default_factory=CycleBinning, description="Bins of the rainflow counts of load and stroke."
    )
    equivalent_loads: list[EquivalentLoad] | None = Field(
        None,
        min_length=1,
        max_length=MAX_EQUIVALENT_LOADS,
        description="Damage-equivalent loads of the load count to give, each at a Wöhler exponent and reference "
        "cycles (wetb eq_load, IEC TS 62600-3).",
    )
    sn_curve: SNCurve | None = Field(
        None, description="S-N curve of the load range the Palmgren-Miner damage of the load count is given against."
    )
    sine_id: Identifier | None = Field(None, description="Identifier of the fatigue requirement (the equivalent sine).")
    step_id: Identifier | None = Field(
        None, description="Identifier of the thermal requirement (the equivalent stall step)."
    )


class Mission(_Section):
    """Mission profiles (paper sections 4.4-4.6)."""

    profiles: list[ProfileRef] = Field(min_length=1, description="Profiles referenced by the spec.")
    equivalents: Equivalents = Field(default_factory=Equivalents, description="Equivalent profile settings.")
    load_tolerance: Share = Field(
        0.1, description="check --deep: largest RMS gap between recorded moment and load model, share of its RMS. [-]"
    )


class Reducer(_Section):
    """A reducer technology and the ratios it reaches (paper 4.5.1)."""

    name: Identifier = Field(description="Technology name, e.g. spur.")
    min_ratio: quantity(u.DIMENSIONLESS, ge=1) = Field(1.0, description="Lowest ratio. [-]")
    max_ratio: quantity(u.DIMENSIONLESS, ge=1) = Field(description="Highest ratio. [-]")


class ReferenceMotor(_Section):
    """The motor the scaling laws start from (J ~ T^(5/3.5), speed ~ T^(-1/3.5), mass ~ T^(3/3.5))."""

    peak_torque: Torque = Field(description="[N*m]")
    rotor_inertia: quantity(u.INERTIA, gt=0) = Field(description="[kg*m^2]")
    max_speed: quantity(u.ANGULAR_SPEED, gt=0) = Field(description="[rad/s]")
    mass: quantity(u.MASS, gt=0) = Field(description="[kg]")


def _default_reducers() -> list[Reducer]:
    # paper 4.5.1: two spur stages <= 25:1, epicyclic <= 100:1, harmonic <= 300:1; the lower
    # ends are the usual ones of each technology (one spur stage reaches about 5:1 alone)
    return [
        Reducer(name="direct", min_ratio=1.0, max_ratio=1.0),
        Reducer(name="spur", min_ratio=2.0, max_ratio=25.0),
        Reducer(name="epicyclic", min_ratio=3.0, max_ratio=100.0),
        Reducer(name="harmonic", min_ratio=30.0, max_ratio=300.0),
    ]


def _default_reference_motor() -> ReferenceMotor:
    # order-of-magnitude values of a small high-speed permanent-magnet servomotor (1 N*m
    # peak, 4e-6 kg*m^2 rotor, 15 000 rpm, 1 kg), not a manufacturer's datasheet: set
    # architecture.reference_motor from a real one for real sizing; SI floats, so built
    # without the parser (which refuses bare numbers for dimensioned fields)
    return ReferenceMotor.model_construct(
        peak_torque=1.0, rotor_inertia=4e-6, max_speed=15000 * 2 * 3.141592653589793 / 60, mass=1.0
    )


class Architecture(_Section):
    """Architecture choice tools (paper 4.5): technologies, scaling laws, inertia threshold."""

    screw_pitch: quantity(u.SCREW_LEAD, gt=0) | None = Field(
        None, description="Screw lead for the selection; default transmission.screw_pitch, else 5 mm. [m/rev]"
    )
    reducers: list[Reducer] = Field(
        default_factory=_default_reducers, min_length=1, description="Reducer technologies."
    )
    reference_motor: ReferenceMotor = Field(
        default_factory=_default_reference_motor, description="Reference motor of the scaling laws."
    )
    inertia_threshold: Share = Field(
        0.01, description="Inertia share under which inertia is negligible; paper 1 %. [-]"
    )


class Person(_Section):
    """Someone who signs the document: a name and a role."""

    name: str = Field(min_length=1, max_length=200, description="Name, e.g. J. Martin.")
    role: str | None = Field(None, max_length=200, description="Role or function, e.g. Actuation systems engineer.")


def _people(value: Any) -> Any:
    return [value] if isinstance(value, dict) else value


class _OneOrList:
    """The JSON Schema of a list that also takes its one item alone."""

    def __get_pydantic_json_schema__(self, core_schema, handler):
        plain = handler(core_schema)
        return {"anyOf": [plain["items"], plain], "description": plain.get("description", "")}


People = Annotated[list[Person], WrapValidator(lambda v, handler: handler(_people(v))), _OneOrList()]


class Revision(_Section):
    """One entry of the revision history."""

    revision: str = Field(min_length=1, max_length=20, description="Revision or issue, e.g. A, B, 2.")
    date: Date = Field(description="Date of the revision, ISO 8601 (2026-05-01).")
    description: str = Field(min_length=1, max_length=2000, description="What changed.")
    author: str | None = Field(None, max_length=200, description="Who made the change.")


class DocumentControl(_Section):
    """Document control (MIL-STD-961 front matter): number, revision, status, signatures, history.

    Rendered as the document's title block and its revision-history table; the date is also the
    date of the ReqIF file. Without a date the document takes SOURCE_DATE_EPOCH, else today.
    """

    number: str | None = Field(None, max_length=64, description="Document number, e.g. ELV-SPEC-0042.")
    title: str | None = Field(None, max_length=200, description="Title; default: the actuator's name.")
    revision: str | None = Field(
        None, max_length=20, description="Revision or issue; default: the last entry of the revision history."
    )
    date: Date | None = Field(None, description="Date of this revision, ISO 8601 (2026-05-01).")
    status: Literal["draft", "in review", "approved", "released", "superseded"] = Field(
        "draft", description="Status of this revision."
    )
    organisation: str | None = Field(None, max_length=200, description="Issuing organisation (the aircraft maker).")
    classification: str | None = Field(None, max_length=200, description="Security or commercial classification.")
    distribution: str | None = Field(
        None, max_length=1000, description="Distribution statement, e.g. who may receive the document."
    )
    scope: str | None = Field(
        None,
        max_length=4000,
        description="What the document is for, in the issuer's words (paragraphs at blank lines): the first "
        "text of 1 Scope, before what the spec's sections cover.",
    )
    prepared_by: People = Field(default_factory=list, description="Who prepared it: {name, role}, or a list.")
    checked_by: People = Field(default_factory=list, description="Who checked it: {name, role}, or a list.")
    approved_by: People = Field(default_factory=list, description="Who approved it: {name, role}, or a list.")
    revisions: list[Revision] = Field(default_factory=list, description="Revision history, oldest first.")
    requirements: Literal["least-pair", "pass-region"] = Field(
        "least-pair",
        description="How the speed and acceleration limits in the frame of dynamics.at are made normative. "
        "least-pair: as capability minima, the least pair of limits [m/s and m/s^2, or rad/s and rad/s^2] "
        "with which the saturated model (paper fig 7) meets every dynamic requirement strictly (raised where "
        "a stated or hinge limit asks more); compliance with the steps and the harmonic table is verified "
        "with the supplier's own limits. pass-region: the same, and the model's pass region as a joint "
        "requirement: a table of the acceleration limits that meet every dynamic requirement at each speed "
        "limit.",
    )

    @model_validator(mode="after")
    def _history_ends_here(self) -> Self:
        if self.revisions and self.revision is not None and self.revisions[-1].revision != self.revision:
            raise PydanticCustomError(
                "incomplete",
                "revision {rev} is not the last entry of the revision history ({last})",
                {"rev": repr(self.revision), "last": repr(self.revisions[-1].revision)},
            )
        dates = [r.date for r in self.revisions]
        if dates != sorted(dates):
            raise PydanticCustomError("incomplete", "the revision history must be listed oldest first", {})
        return self

    @property
    def current_revision(self) -> str | None:
        return self.revision or (self.revisions[-1].revision if self.revisions else None)

    @property
    def current_date(self) -> datetime.date | None:
        return self.date or (self.revisions[-1].date if self.revisions else None)


class Spec(_Section):
    """An emaspec requirement spec, format version 1."""

    model_config = ConfigDict(title="emaspec spec, format 1")

    emaspec: Literal[1] = Field(description="Format version of the spec; this emaspec reads version 1.")
    ignore: list[str] = Field(
        default_factory=list,
        max_length=MAX_CODES,
        description="Finding codes suppressed for this spec, e.g. EMA-SPEC-015.",
    )
    actuator: Actuator
    document: DocumentControl | None = Field(
        None, description="Document control: number, revision, status, signatures, revision history."
    )
    dynamics: Dynamics | None = None
    limits: Limits | None = None
    motor: Motor | None = None
    transmission: Transmission | None = None
    screw: Screw | None = Field(None, description="Rolling screw: whirling speed, d·n and buckling (paper section 2).")
    rod_end: RodEnd | None = Field(None, description="Rod end (spherical plain bearing): friction and heating.")
    housing: Housing | None = Field(None, description="Housing: stress against yield, fatigue (paper section 2).")
    power_electronics: PowerElectronics | None = Field(
        None, description="Power modules: breakdown voltage, current, switching frequency (paper section 2)."
    )
    thermal: Thermal | None = None
    endurance: Endurance | None = None
    kinematics: Kinematics | None = None
    load: Load | None = None
    mission: Mission | None = None
    architecture: Architecture = Field(default_factory=Architecture)
