"""The reduced-profile document: what ``emaspec reduce`` writes and ``render``/``compare`` read.

A contract, versioned by its top-level ``emaspec_reduced: 1``. It holds no raw sample:
extremes, RMS values, damage integrals, binned distributions (at most MAX_SERIES
points), the equivalent profiles with their parameters and the proof that they
reproduce the mission, and provenance. Values SI; numbers rounded to SIGNIFICANT digits
so that the same inputs give byte-identical files, except numbers k 2^n with |k| < 64
(the rainflow bin widths and edges), kept exact.

Its last key, ``content_sha256``, is the SHA-256 of the rest of its content (canonical JSON:
keys sorted, no spaces; the same for the YAML and the JSON form), written by ``reduce`` and
checked by :func:`read_reduced` (``render --reduced``): a reduced document is the record of
a reduction, not a file to edit; a figure changed by hand is refused, as one without its
digest. Its numbers are checked too, each refusal at its line and column: finite, of the
sign their quantity has (a duration, a damage, an RMS value, a count: never negative) and
the totals that must agree (the life's count and the profiles', the damage and its
distribution over the stroke, the extremes and the profiles', a proof's ratio, a stroke
used and its ends).
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from emaspec.errors import SourceError, UsageError

SIGNIFICANT = 6
MAX_SERIES = 2000
VERSION = 1


class _Doc(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, defer_build=True)


class Located(_Doc):
    """An extreme: its value and when (time [s]) and where (actuator position [m or rad]) it occurs."""

    value: float = Field(description="Largest magnitude, SI.")
    time: float = Field(description="When, from the record's start. [s]")
    position: float = Field(description="Where, actuator position about zero deflection. [m or rad]")
    phase: str | None = Field(None, description="Flight phase at that time, if the record labels phases.")


class Extremes(_Doc):
    """Extremes at the actuator (rapid degradation, paper 4.4.1)."""

    max_force: Located = Field(description="Largest |load|. [N or N*m]")
    max_speed: Located = Field(description="Largest |speed|. [m/s or rad/s]")
    max_acceleration: Located = Field(description="Largest |acceleration|. [m/s^2 or rad/s^2]")
    stroke_min: float = Field(description="Lowest position used. [m or rad]")
    stroke_max: float = Field(description="Highest position used. [m or rad]")
    stroke_used: float = Field(description="stroke_max - stroke_min. [m or rad]")


class Damage(_Doc):
    """Damage integrals Q+ and Q- (paper eq 17, 18): |F_contact|^j |V|^k dt summed. [N^j (m/s)^k s]"""

    j: float
    k: float
    q_plus: float = Field(description="Side carrying positive loads.")
    q_minus: float = Field(description="Side carrying negative loads.")


class DynamicLoad(_Doc):
    """The equivalent dynamic load of a rolling screw (or bearing) over the travelled distance.

    F_RMC = (integral |F|^3 |V| dt / integral |V| dt)^(1/3), the root mean cube of the load
    weighted by distance (the Lundberg-Palmgren cube law of screw and ball-bearing
    catalogues, paper section 2); with the distance in revolutions L, the basic dynamic load
    rating it implies at 10^6 revolutions is C = F_RMC (L / 10^6)^(1/3): the catalogue value
    the screw's rating must exceed.
    """

    f_rmc: float = Field(description="Root mean cube load over the distance. [N or N*m]")
    distance: float = Field(description="Distance travelled, integral of |V| dt. [m or rad]")
    revolutions: float | None = Field(
        None, description="The distance in screw turns (distance / lead) or output revolutions (rotary). [-]"
    )
    rating: float | None = Field(
        None, description="F_RMC (revolutions / 10^6)^(1/3): the dynamic load rating needed. [N or N*m]"
    )


class CycleCount(_Doc):
    """A rainflow count (ASTM E1049-85; half cycles count 0.5) of the history (flights in a row, their
    residues joined), binned: n ranges by n means of one width (n = 32 unless the spec says)."""

    width: float | None = Field(
        description="Bin width: the spec's (mission.equivalents.rainflow), else a power of two in SI units; null "
        "without cycles."
    )
    range_edges: list[float] = Field(description="Range bin edges, k width for k = 0..n. [N, N*m, m or rad]")
    mean_edges: list[float] = Field(description="Mean bin edges, (k - n/2) width for k = 0..n. [N, N*m, m or rad]")
    cells: list[list[float]] = Field(
        description="The non-zero cells of the matrix: [range bin, mean bin, cycles], bins from 0."
    )
    cycles: float = Field(description="Cycles in all. [-]")
    spectrum: list[float] = Field(
        description="Load spectrum: cycles whose range is at least range_edges[k], k = 0..n - 1. [-]"
    )


class EquivalentLoadFigure(_Doc):
    """A damage-equivalent load of the load count: L_eq = (sum n_i S_i^m / N_ref)^(1/m), S_i the ranges."""

    exponent: float = Field(description="Wöhler exponent m. [-]")
    cycles: float = Field(description="Reference cycles N_ref. [-]")
    load: float = Field(description="The equivalent load range L_eq. [N or N*m]")


class MinerDamage(_Doc):
    """Palmgren-Miner damage of the load count against the spec's S-N curve (mission.equivalents.sn_curve)."""

    damage: float = Field(description="D = sum n_i / N(S_i); 1 is the predicted failure. [-]")
    above_knee: float = Field(description="The share of D done by ranges at or above the knee. [-]")


class Cycles(_Doc):
    """Rainflow counts of the actuator load and of the actuator position (stroke); the load spectrum's
    figures the spec asks for (mission.equivalents: equivalent_loads, sn_curve)."""

    load: CycleCount
    stroke: CycleCount
    # left out of the document when the spec asks for neither (a document is the same bytes as before them)
    equivalent_loads: list[EquivalentLoadFigure] = Field(default_factory=list, exclude_if=lambda v: not v)
    miner: MinerDamage | None = Field(None, exclude_if=lambda v: v is None)


class PhaseFigures(_Doc):
    """One flight phase of one profile."""

    phase: str
    duration: float = Field(description="[s]")
    fatigue: Damage
    wear: Damage
    max_force: float = Field(description="[N or N*m]")
    max_speed: float = Field(description="[m/s or rad/s]")
    max_acceleration: float = Field(description="[m/s^2 or rad/s^2]")
    dynamic_load: DynamicLoad | None = None
    cycles: Cycles | None = Field(None, description="The phase's samples counted as one series, in time order.")


class DynamicFilter(_Doc):
    """The saturated second-order model a profile's position went through (paper 4.1.2, 4.2.1, fig 7)."""

    natural_frequency: float = Field(description="wn of the spec's dynamic model. [rad/s]")
    damping: float = Field(description="xi. [-]")
    speed_limit: float | None = Field(
        None, description="Speed limit V in the record's frame; null where none (the linear loop). [m/s or rad/s]"
    )
    acceleration_limit: float | None = Field(
        None, description="Acceleration limit A in the record's frame; null where none. [m/s^2 or rad/s^2]"
    )
    source: str = Field(
        description="Where V and A come from: stated (the spec's max_speed and max_acceleration, with which the "
        "model meets every dynamic requirement), normative (the pair the document states: the most severe of the "
        "stated, the verified least pair and the hinge's, raised until the model meets every dynamic requirement "
        "strictly), verified (the least pair of the model's pass region), linear "
        "(no limit: only the unsaturated loop meets a step), paper (the paper's bounds, unverified)."
    )
    note: str = Field("", description="The same in one sentence.")


class Adaptation(_Doc):
    """How much the dynamic (and load) adaptation changed the record (paper 4.1.2, 4.2.1)."""

    dynamics_filtered: bool
    load_recomputed: bool
    dynamic_filter: DynamicFilter | None = Field(
        None, description="The model the position was filtered through, where it was (dynamics_filtered)."
    )
    position_rms: float = Field(description="RMS of the position change. [m or rad]")
    position_max: float = Field(description="Largest position change. [m or rad]")
    position_relative_rms: float = Field(description="RMS change over RMS position. [-]")
    load_rms: float = Field(description="RMS of the load change. [N or N*m]")
    load_max: float = Field(description="Largest load change. [N or N*m]")
    load_relative_rms: float = Field(description="RMS change over RMS load. [-]")


class ThermalFigures(_Doc):
    """Thermal figures of one profile with its rest time (paper 4.6)."""

    rms_plain: float = Field(description="sqrt(mean F^2) over the flight, eq 20 unfiltered. [N or N*m]")
    rms_filtered: float = Field(description="sqrt(max over time of the filtered F^2) with the spec's model. [N or N*m]")
    peak_time: float = Field(description="When the filtered F^2 peaks. [s]")
    rest_time: float = Field(description="Rest added after the flight. [s]")
    start: str = Field(
        "cold",
        description="cold: the flight starts cold (the rest cannot change the peak); periodic: from the state "
        "that repeated flights with their rest settle to.",
    )
    envelope_rms_filtered: float = Field(
        description="Largest rms_filtered over the paper's parameter ranges. [N or N*m]"
    )
    envelope_model: str = Field(description="The model of the envelope's worst case.")


class SegmentProvenance(_Doc):
    """One file of a flight recorded in several (segments, joined in order into one record)."""

    file: str
    sha256: str
    rows: int = Field(description="Data rows read from it. [-]")


class ClockProvenance(_Doc):
    """One clock of a record (a multi-rate or resampled one): a time column and the channels sampled with it."""

    time: str = Field(description="Its time column.")
    channels: list[str] = Field(description="The roles sampled with it.")
    samples: int = Field(description="Its samples, exact duplicates dropped. [-]")
    step: float | None = Field(description="Its own step, the mean of its first 65 536 steps. [s]")
    jitter: float = Field(description="Largest deviation of one of its steps from its step, share of it. [-]")
    largest_step: float = Field(description="Its longest step between samples. [s]")
    duplicates_dropped: int = Field(description="Exact duplicates dropped. [-]")


class Reading(_Doc):
    """How a record was read (mission.profiles[]: duplicates, jitter, resample, max_gap, multirate,
    segments) and what the read measured; a profile of several flights: added up (the largest
    jitter and step)."""

    duplicates: str = Field(
        "drop-exact", description="The duplicate policy: drop-exact, keep-first, keep-last or error."
    )
    duplicates_dropped: int = Field(0, description="Samples dropped at the time of the one before. [-]")
    duplicate_tolerance: dict[str, float] = Field(
        default_factory=dict,
        exclude_if=lambda v: not v,
        description="Column -> the largest difference drop-exact takes for the same value (duplicate_tolerance). "
        "[SI unit of the column]",
    )
    duplicate_relative: float | None = Field(
        None,
        exclude_if=lambda v: v is None,
        description="Or that difference as a share of each column's range so far (duplicate_tolerance.relative). [-]",
    )
    duplicate_differences: dict[str, float] = Field(
        default_factory=dict,
        exclude_if=lambda v: not v,
        description="Column -> the largest difference between a sample dropped and the one kept at its time (a "
        "drop-exact tolerance, keep-first or keep-last; none: every repeat was exact). [SI unit of the column]",
    )
    jitter: float | None = Field(
        None,
        description="Measured: the largest deviation of a sample step from the record's step, as a share of it; "
        "none when resampled. The reduction's speeds are differences over the record's step. [-]",
    )
    jitter_tolerance: float | None = Field(None, description="The largest jitter accepted (the spec's jitter). [-]")
    largest_step: float | None = Field(
        None, description="The longest step between two samples read (with resample: interpolated across). [s]"
    )
    max_gap: float | None = Field(None, description="With resample: the longest step accepted. [s]")
    trimmed: float = Field(
        0.0, description="Time left out at the record's ends where a multi-rate channel had no sample. [s]"
    )
    clocks: list[ClockProvenance] = Field(
        default_factory=list, description="A multi-rate or resampled record: each of its clocks."
    )


class FileProvenance(_Doc):
    """One file of a profile that names several flights: its hash, not its content."""

    file: str
    sha256: str
    samples: int
    step: float = Field(description="Sample step. [s]")
    duration: float = Field(description="[s]")
    count: int = Field(description="Occurrences over the life. [-]")
    reading: Reading | None = Field(None, description="How it was read and what the read measured.")
    segments: list[SegmentProvenance] = Field(
        default_factory=list, description="A flight in several files: each, in order (at most MAX_SERIES listed)."
    )


class Provenance(_Doc):
    """Where a profile came from: the file's hash, not its content (several files: the hash of their
    sorted hashes and names, the samples and durations added up, each file listed)."""

    id: str
    file: str
    sha256: str
    samples: int
    step: float = Field(description="Sample step. [s]")
    duration: float = Field(description="[s]")
    count: int = Field(description="Occurrences over the life. [-]")
    at: str = Field(description="Frame of the record: hinge or actuator.")
    resampled: bool
    files: list[FileProvenance] = Field(
        default_factory=list, description="A profile of several flights: each file (at most MAX_SERIES listed)."
    )
    reading: Reading | None = Field(None, description="How the record was read and what the read measured.")
    segments: list[SegmentProvenance] = Field(
        default_factory=list, description="A flight in several files: each, in order (at most MAX_SERIES listed)."
    )


class Power(_Doc):
    """Power figures of a profile (paper 4.5.1, fig 20)."""

    peak: float = Field(description="F_max V_max. [W]")
    nominal: float | None = Field(None, description="F_rms (filtered) V_max. [W]")
    rate: float = Field(description="A_max F_max. [W/s]")


class SeverePoints(_Doc):
    """The mission points a motor must be checked on (paper 4.5.1, eq 19): the Pareto fronts of
    (|a|, |F|) in each sign quadrant and the largest-speed point, at most MAX_SERIES of them."""

    acceleration: list[float] = Field(description="[m/s^2 or rad/s^2]")
    force: list[float] = Field(description="[N or N*m]")
    speed: list[float] = Field(description="[m/s or rad/s]")
    profile: list[str] = Field(description="The profile each point comes from.")


class MissionVanDeStraete(_Doc):
    """The spec motor's feasible transmission ratios over the severe points (paper eq 19)."""

    ratio_range: list[float] | None = Field(description="[N_min, N_max], or null if none. [-]")
    least_torque_ratio: float | None = Field(description="Ratio of least peak motor torque in the range. [-]")
    least_peak_torque: float | None = Field(description="[N*m]")


class ProfileReduction(_Doc):
    """One profile, reduced."""

    id: str
    provenance: Provenance
    adaptation: Adaptation
    extremes: Extremes
    fatigue: Damage
    wear: Damage
    phases: list[PhaseFigures] = Field(default_factory=list)
    thermal: ThermalFigures | None = None
    power: Power | None = None
    dynamic_load: DynamicLoad | None = None
    cycles: Cycles | None = None


class Distribution(_Doc):
    """Damage over the stroke (paper fig 17), summed over the life: bins of the actuator position."""

    edges: list[float] = Field(description="Bin edges, one more than the values. [m or rad]")
    fatigue: list[float] = Field(description="Fatigue damage a bin (Q+ + Q-), over the life.")
    wear: list[float] = Field(description="Wear a bin (Q+ + Q-), over the life.")


class TimeDistribution(_Doc):
    """Fatigue damage over time for one profile (fig 17, left), binned to at most MAX_SERIES intervals."""

    id: str
    edges: list[float] = Field(description="Interval edges from the record's start. [s]")
    fatigue: list[float]


class Proof(_Doc):
    """The equivalent profile run through the same integrals: target, obtained, ratio."""

    target: float
    obtained: float
    ratio: float = Field(description="obtained / target. [-]")
    band_target: list[float] = Field(
        default_factory=list, description="[centre, half-width] of the mission's band. [m]"
    )
    band_obtained: list[float] = Field(
        default_factory=list, description="[centre, half-width] of the equivalent's band. [m]"
    )


class EquivalentSine(_Doc):
    """The sinusoidal profile with the mission's fatigue damage over the life (paper 4.4.2).

    Its amplitude gives its own damage band the mission's width (damage_share), never more
    than the stroke the mission used: the sine stays inside it. Where that leaves its band
    narrower than the mission's by more than a stroke bin, ``band_matched`` is false, ``note``
    says so, and ``equivalent_two_level`` is the profile that matches.
    """

    centre: float = Field(description="Centre of the motion. [m or rad]")
    amplitude: float = Field(description="Amplitude. [m or rad]")
    half_stroke_share: float = Field(description="Amplitude over the half stroke used; the paper finds 1.6 %. [-]")
    frequency: float = Field(description="[Hz]")
    load: float = Field(description="Constant load. [N or N*m]")
    cycles: float = Field(description="Cycles over the life. [-]")
    side: str = Field(description="The contact side matched: plus or minus.")
    proof: Proof
    band_matched: bool = Field(
        True, description="Its damage band is the mission's to a stroke bin (false: see equivalent_two_level)."
    )
    note: str = Field("", description="Where the band is not matched: why, in one sentence.")


class SineLevel(_Doc):
    """One level of a two-level profile: a sine about ``centre``, repeated ``cycles`` times."""

    centre: float = Field(description="Centre of the motion. [m or rad]")
    amplitude: float = Field(description="Amplitude. [m or rad]")
    cycles: float = Field(description="Cycles over the life. [-]")


class EquivalentTwoLevel(_Doc):
    """Two sine levels at the two ends of the stroke used, with the mission's damage and damage band.

    Where no single sine inside the stroke used has the mission's damage band (its damage
    is nearer the stroke's ends than a sine's), two sines of amplitude a, centred at
    c -+ (R - a) (c, R the centre and half of the stroke used), the same frequency and load as
    the equivalent sine, half the cycles each. Damage (paper eq 17-18, constant load, k = 1):
    each cycle F_side^j 4 a on the side the load presses; its band holding damage_share s of
    the damage is R - 2 a (1 - s) either side of c, so a = (R - h) / (2 (1 - s)) for the
    mission's half-width h (emaspec.physics.fatigue.end_sine_amplitude).
    """

    levels: list[SineLevel]
    frequency: float = Field(description="[Hz]")
    load: float = Field(description="Constant load. [N or N*m]")
    cycles: float = Field(description="Cycles over the life, both levels. [-]")
    side: str = Field(description="The contact side matched: plus or minus.")
    proof: Proof


class EquivalentStep(_Doc):
    """The constant stall load over a stated duration with the mission's worst overheat (paper 4.6.2)."""

    load: float = Field(description="[N or N*m]")
    share_of_max: float = Field(description="load / max_force; the paper finds 40 %. [-]")
    duration: float = Field(description="[s]")
    duration_source: str = Field(description="The flight phase whose duration it takes, or 'stated'.")
    governing_model: str
    proof: Proof


class ThermalSeries(_Doc):
    """The worst profile's filtered F^2 over time with the governing model (fig 22), decimated."""

    id: str
    model: str
    time: list[float] = Field(description="[s]")
    filtered_square_load: list[float] = Field(description="[N^2 or (N*m)^2]")
    step_model: str = Field("", description="The model of the equivalent step's response below.")
    step_time: list[float] = Field(default_factory=list, description="[s]")
    step_filtered_square_load: list[float] = Field(
        default_factory=list, description="The equivalent stall step's filtered F^2, from cold. [N^2 or (N*m)^2]"
    )


class MotorDuty(_Doc):
    """The spec motor under the mission's continuous duty (paper 4.5, 4.6): nominal torque, winding temperature."""

    rms_load: float = Field(description="Filtered RMS load the motor is sized on (paper 4.5). [N or N*m]")
    rms_load_source: str = Field(description="spec model, or envelope (no thermal model stated).")
    rms_torque: float = Field(description="Motor torque that load needs, F_rms k / eta. [N*m]")
    nominal_torque: float | None = Field(None, description="motor.nominal_torque. [N*m]")
    torque_margin: float | None = Field(None, description="nominal_torque / rms_torque - 1. [-]")
    step_losses: float | None = Field(None, description="Copper losses R_ll I^2 under the equivalent stall step. [W]")
    thermal_resistance: float | None = Field(None, description="R_th winding to ambient. [K/W]")
    ambient_temperature: float | None = Field(None, description="[K]")
    peak_temperature: float | None = Field(
        None, description="Winding temperature the stall step reaches from cold: T_amb + R_th P_J s(D). [K]"
    )
    steady_temperature: float | None = Field(None, description="The stall step held for ever: T_amb + R_th P_J. [K]")
    temperature_limit: float | None = Field(None, description="Winding temperature limit. [K]")
    temperature_limit_source: str | None = Field(None, description="Where the limit comes from.")
    temperature_margin: float | None = Field(None, description="temperature_limit - peak_temperature. [K]")


class JunctionClass(_Doc):
    """One class of junction-temperature cycles: swing and mean bins (emaspec.physics.junction)."""

    swing: float = Field(description="Upper edge of the swing class dT_j. [K]")
    mean: float = Field(description="Centre of the mean-temperature class T_j,mean. [K]")
    cycles: float = Field(description="Cycles of the class over the life. [-]")
    heating_time: float = Field(description="Longest heating time t_on of the class's cycles. [s]")


class JunctionCycles(_Doc):
    """The power module's junction temperature over the mission: its rainflow count over the life and the
    stated lifetime model's Palmgren-Miner damage (emaspec.physics.junction)."""

    model: str = Field(description="Lifetime model: CIPS2008, LESIT or CoffinManson.")
    damage: float = Field(description="Palmgren-Miner damage over the life, sum n / N_f. [-]")
    cycles: float = Field(description="Cycles over the life (half cycles as 0.5). [-]")
    highest: float = Field(description="Hottest junction temperature. [K]")
    coolant: float = Field(description="Coolant temperature, the junction at rest. [K]")
    classes: list[JunctionClass] = Field(description="The classes of the largest swings, largest first.")


class MissionReduction(_Doc):
    """The whole mission over the life: every profile times its count."""

    life_count: int = Field(description="Sum of the profiles' counts. [-]")
    fatigue: Damage
    wear: Damage
    extremes: Extremes
    distribution: Distribution
    time_distributions: list[TimeDistribution] = Field(default_factory=list)
    equivalent_sine: EquivalentSine | None = None
    equivalent_two_level: EquivalentTwoLevel | None = None
    equivalent_step: EquivalentStep | None = None
    thermal_series: ThermalSeries | None = None
    severe_points: SeverePoints | None = None
    van_de_straete: MissionVanDeStraete | None = None
    motor: MotorDuty | None = None
    dynamic_load: DynamicLoad | None = None
    cycles: Cycles | None = Field(None, description="Every profile's counts times its count.")
    junction: JunctionCycles | None = Field(
        None, exclude_if=lambda v: v is None, description="The power module's junction cycles over the life."
    )


class ReducedDocument(_Doc):
    """emaspec reduced-profile document, version 1."""

    model_config = ConfigDict(title="emaspec reduced profiles, version 1")

    emaspec_reduced: int = Field(VERSION, description="Version of this document's format.")
    emaspec_version: str
    spec: dict = Field(description="file, id, sha256 of the spec the reduction used.")
    position_unit: str = Field(description="m (linear actuator) or rad (rotary).")
    load_unit: str = Field(description="N or N*m.")
    settings: dict = Field(description="The equivalents' settings and the thermal model used.")
    profiles: list[ProfileReduction]
    mission: MissionReduction
    content_sha256: str | None = Field(
        None,
        description="SHA-256 of the rest of the document (canonical JSON: keys sorted, no spaces), written by "
        "reduce and checked by render --reduced: the document is not edited by hand.",
    )


def _round(value, digits: int = SIGNIFICANT):
    if isinstance(value, float):
        if not math.isfinite(value) or value == 0.0:
            return None if not math.isfinite(value) else 0.0
        if (math.frexp(value)[0] * 64).is_integer():
            # k 2^n with |k| < 64 (a rainflow bin width and its edges): kept exact, since six
            # digits would turn 2^-9 m into 0.00195312 and the edges off their multiples
            return value
        return float(f"{value:.{digits}g}")
    if isinstance(value, dict):
        return {k: _round(v, digits) for k, v in value.items()}
    if isinstance(value, list):
        return [_round(v, digits) for v in value]
    return value


DIGEST_KEY = "content_sha256"


def content_digest(data: dict) -> str:
    """The SHA-256 of a reduced document's content as plain data, its own digest left out."""
    content = {k: v for k, v in data.items() if k != DIGEST_KEY}
    text = json.dumps(content, sort_keys=True, separators=(",", ":"), ensure_ascii=False, allow_nan=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def as_data(doc: ReducedDocument) -> dict:
    """The document as plain data, numbers rounded to SIGNIFICANT digits, its content's digest last."""
    data = _round(doc.model_dump(mode="json"))
    data.pop(DIGEST_KEY, None)
    data[DIGEST_KEY] = content_digest(data)
    return data


def to_yaml(doc: ReducedDocument) -> str:
    import yaml

    return yaml.safe_dump(as_data(doc), sort_keys=False, allow_unicode=True, width=100)


def to_json(doc: ReducedDocument) -> str:
    return json.dumps(as_data(doc), indent=2, ensure_ascii=False) + "\n"


def reduced_schema_text() -> str:
    schema = ReducedDocument.model_json_schema()
    return json.dumps({"$schema": "https://json-schema.org/draft/2020-12/schema", **schema}, indent=2) + "\n"


# ---- reading one back: render --reduced -----------------------------------------------------


def read_reduced(path: Path) -> ReducedDocument:
    """The reduced document at ``path`` (YAML or JSON, as reduce wrote it), validated; UsageError
    naming the file (and the line and column of a value) for one that is not as reduce wrote it."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        said = exc.strerror if isinstance(exc, OSError) else "not UTF-8 text"
        raise UsageError(f"{path}: cannot read the reduced document: {said}") from None
    return parse_reduced(text, str(path))


def parse_reduced(text: str, file: str) -> ReducedDocument:
    """A reduced document's text (see read_reduced); ``file`` is the name messages carry."""
    from emaspec.spec.yamlsource import load_yaml

    if not text.strip():
        raise UsageError(f"{file}: not a reduced document (emaspec_reduced: {VERSION}): the file is empty")
    try:
        data, source = load_yaml(text)
    except SourceError as exc:
        raise UsageError(f"{file}:{exc.mark.line}:{exc.mark.column}: {exc.message}") from None
    version = data.get("emaspec_reduced") if isinstance(data, dict) else None
    if type(version) is not int or version != VERSION:
        raise UsageError(f"{file}: not a reduced document (emaspec_reduced: {VERSION})")

    def refuse(path: tuple, message: str) -> UsageError:
        mark = source.value(path)
        where = ".".join(str(p) for p in path) or "the document"
        return UsageError(f"{file}:{mark.line}:{mark.column}: {where}: {message}")

    bad = next(_non_finite(data, ()), None)
    if bad is not None:
        raise refuse(bad, "must be a finite number (reduce writes no NaN or infinity)")
    try:
        # strict: true is not 1, "5" is not 5
        doc = ReducedDocument.model_validate(data, strict=True)
    except ValidationError as exc:
        first = exc.errors(include_url=False)[0]
        raise refuse(tuple(first["loc"]), first["msg"].replace("Input should be", "must be")) from None
    problem = next(_content_problems(doc), None)
    if problem is not None:
        raise refuse(*problem)
    written = data.get(DIGEST_KEY)
    if written is None:
        raise UsageError(
            f"{file}: has no {DIGEST_KEY} (the digest reduce writes of its content): not written by this "
            "emaspec's reduce; reduce the spec again"
        )
    if written != content_digest(data):
        mark = source.value((DIGEST_KEY,))
        raise UsageError(
            f"{file}:{mark.line}:{mark.column}: its content does not match its {DIGEST_KEY}: it was changed after "
            "emaspec reduce wrote it; a reduced document is not edited by hand: reduce the spec again"
        )
    return doc


def _non_finite(value, path: tuple):
    """The paths of the NaN and infinite numbers in plain data."""
    if isinstance(value, float) and not math.isfinite(value):
        yield path
    elif isinstance(value, dict):
        for k, v in value.items():
            yield from _non_finite(v, (*path, k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from _non_finite(v, (*path, i))


# fields of each part that are magnitudes (durations, damages, RMS values, counts, rates): never
# negative; and those that are strictly positive (a sample step, exponents, a sine's frequency)
_NON_NEGATIVE = {
    Located: ("value", "time"),
    Extremes: ("stroke_used",),
    Damage: ("q_plus", "q_minus"),
    DynamicLoad: ("f_rmc", "distance", "revolutions", "rating"),
    CycleCount: ("cycles", "spectrum"),
    PhaseFigures: ("duration", "max_force", "max_speed", "max_acceleration"),
    Adaptation: ("position_rms", "position_max", "position_relative_rms", "load_rms", "load_max", "load_relative_rms"),
    ThermalFigures: ("rms_plain", "rms_filtered", "peak_time", "rest_time", "envelope_rms_filtered"),
    SegmentProvenance: ("rows",),
    ClockProvenance: ("samples", "jitter", "largest_step", "duplicates_dropped"),
    Reading: ("duplicates_dropped", "jitter", "jitter_tolerance", "largest_step", "trimmed"),
    FileProvenance: ("samples", "duration"),
    Provenance: ("samples", "duration"),
    Power: ("peak", "nominal", "rate"),
    Distribution: ("fatigue", "wear"),
    TimeDistribution: ("fatigue",),
    Proof: ("target", "obtained", "ratio"),
    EquivalentSine: ("amplitude", "half_stroke_share", "cycles"),
    SineLevel: ("amplitude", "cycles"),
    EquivalentTwoLevel: ("cycles",),
    EquivalentStep: ("load", "share_of_max", "duration"),
    ThermalSeries: ("time", "filtered_square_load", "step_time", "step_filtered_square_load"),
    MotorDuty: ("rms_load", "rms_torque", "step_losses"),
}
_POSITIVE = {
    Damage: ("j", "k"),
    CycleCount: ("width",),
    DynamicFilter: ("natural_frequency", "damping", "speed_limit", "acceleration_limit"),
    ClockProvenance: ("step",),
    Reading: ("max_gap",),
    FileProvenance: ("step", "count"),
    Provenance: ("step", "count"),
    EquivalentSine: ("frequency",),
    EquivalentTwoLevel: ("frequency",),
    MotorDuty: ("thermal_resistance", "ambient_temperature", "peak_temperature", "steady_temperature"),
    MissionReduction: ("life_count",),
}
# totals that agree: as reduce writes them, each figure rounded to SIGNIFICANT digits; a sum of
# such figures (all of one sign) is within 1e-5 of its own; a hand edit beyond it is caught here,
# any other by the digest
_AGREE = 1e-4


def _parts(model: BaseModel, path: tuple):
    """Every part of the document, with its path."""
    yield model, path
    for name in type(model).model_fields:
        value = getattr(model, name)
        if isinstance(value, BaseModel):
            yield from _parts(value, (*path, name))
        elif isinstance(value, list):
            for i, item in enumerate(value):
                if isinstance(item, BaseModel):
                    yield from _parts(item, (*path, name, i))


def _content_problems(doc: ReducedDocument):
    """(path, message) of each figure of the wrong sign and each total that does not agree."""
    for part, path in _parts(doc, ()):
        for rule, fields in (("negative", _NON_NEGATIVE), ("positive", _POSITIVE)):
            for name in fields.get(type(part), ()):
                value = getattr(part, name)
                values = value if isinstance(value, list) else [value]
                for i, x in enumerate(values):
                    wrong = x is not None and (x < 0 if rule == "negative" else x <= 0)
                    if wrong:
                        at = (*path, name, i) if isinstance(value, list) else (*path, name)
                        need = "must not be negative" if rule == "negative" else "must be above 0"
                        yield at, f"{need} (a magnitude), got {x!r}"
        if isinstance(part, Extremes):
            if part.stroke_max < part.stroke_min:
                yield (*path, "stroke_max"), f"{part.stroke_max!r} is below stroke_min {part.stroke_min!r}"
            if not _agree(
                part.stroke_used, part.stroke_max - part.stroke_min, abs(part.stroke_max), abs(part.stroke_min)
            ):
                yield (*path, "stroke_used"), f"{part.stroke_used!r} is not stroke_max - stroke_min"
        if isinstance(part, Proof) and part.target > 0 and not _agree(part.ratio, part.obtained / part.target):
            yield (*path, "ratio"), f"{part.ratio!r} is not obtained / target ({part.obtained / part.target:.6g})"
        if isinstance(part, (Distribution, TimeDistribution)):
            edges = part.edges
            if any(b <= a for a, b in itertools.pairwise(edges)):
                yield (*path, "edges"), "must increase"
    yield from _totals(doc)


def _agree(a: float, b: float, *scale: float) -> bool:
    return abs(a - b) <= _AGREE * max(abs(a), abs(b), *scale)


def _totals(doc: ReducedDocument):
    mission, profiles = doc.mission, doc.profiles
    counts = sum(p.provenance.count for p in profiles)
    if mission.life_count != counts:
        yield ("mission", "life_count"), f"{mission.life_count} is not the sum of the profiles' counts ({counts})"
    for name in ("fatigue", "wear"):
        damage = getattr(mission, name)
        spread = sum(getattr(mission.distribution, name))
        if not _agree(damage.q_plus + damage.q_minus, spread):
            yield (
                ("mission", name, "q_plus"),
                f"q_plus + q_minus ({damage.q_plus + damage.q_minus:.6g}) is not the damage of "
                f"mission.distribution.{name} ({spread:.6g})",
            )
    for i, td in enumerate(mission.time_distributions):
        profile = next((p for p in profiles if p.id == td.id), None)
        if profile is None:
            yield ("mission", "time_distributions", i, "id"), f"{td.id!r} is no profile of the document"
        elif not _agree(profile.fatigue.q_plus + profile.fatigue.q_minus, sum(td.fatigue)):
            k = profiles.index(profile)
            yield (
                ("profiles", k, "fatigue", "q_plus"),
                f"q_plus + q_minus ({profile.fatigue.q_plus + profile.fatigue.q_minus:.6g}) is not the damage of "
                f"its mission.time_distributions[{i}] ({sum(td.fatigue):.6g})",
            )
    ext = mission.extremes
    for name in ("max_force", "max_speed", "max_acceleration"):
        most = max(getattr(p.extremes, name).value for p in profiles) if profiles else 0.0
        if not _agree(getattr(ext, name).value, most):
            yield ("mission", "extremes", name, "value"), f"is not the largest of the profiles' ({most!r})"
    if profiles:
        low, high = min(p.extremes.stroke_min for p in profiles), max(p.extremes.stroke_max for p in profiles)
        for name, edge in (("stroke_min", low), ("stroke_max", high)):
            if not _agree(getattr(ext, name), edge, abs(low), abs(high)):
                yield ("mission", "extremes", name), f"is not the profiles' ({edge!r})"
    step = mission.equivalent_step
    if step is not None and ext.max_force.value > 0 and not _agree(step.share_of_max, step.load / ext.max_force.value):
        yield (
            ("mission", "equivalent_step", "share_of_max"),
            f"{step.share_of_max!r} is not load / mission.extremes.max_force ({step.load / ext.max_force.value:.6g})",
        )
