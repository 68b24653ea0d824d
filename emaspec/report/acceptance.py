"""Each requirement's verification: its test conditions and its pass/fail criterion, and its rationale in one line.

A post-pass over the requirement sections (build_document calls ``complete`` once): every
Requirement gets ``conditions`` (what the test, analysis or inspection is made at: demand, the
frequency points, the step, the load, the temperature, the duration) and ``acceptance`` (a
criterion a test engineer applies: the measured figure against the requirement's own value, with
the measurement uncertainty the result must be within), as a MIL-STD-961 section 4 states them.
The value in each criterion is the requirement's displayed value itself (``Requirement.value``),
so the criterion never says another number than the shall it verifies.

The family of a requirement is found from its identifier (emaspec.spec.ids maps every identifier
the spec can carry to its spec path), never from its words; a requirement of a family this module
does not know (a new one) gets the criterion its method, quantity, bound and value give.

Tolerances (the measurement uncertainty each criterion allows) are engineering choices, stated in
the criterion so that a supplier prices the test bench they need:

- gain 0.1 dB (1.2 % of amplitude): a tenth of the tightest band the shipped specs state (±0.7 dB);
- phase 0.5 deg: a tenth of the smallest phase margin over a band's bound a loop designer keeps;
- times: one sample at a sampling period of a two-hundredth of the time bound (0.5 %);
- overshoot: 0.5 % of the step;
- speed 1 %, acceleration 2 % (a second difference doubles the noise of a first one), load 1 %:
  the class of a calibrated load cell and position sensor on an actuator bench;
- the mission's equivalent profiles: motion and load within ±2 % of the plan's values
  (emaspec.reduction.bench), which moves their damage (cube law) by about ±6 %.

A test is made at the standard atmospheric conditions for measurements and tests (IEC 60068-1:
15 °C to 35 °C) unless its conditions name another temperature (the thermal step's ambient).
"""

from __future__ import annotations

import dataclasses
import math
import re

from emaspec.analyses.constraints import parse_path
from emaspec.reduction import bench
from emaspec.report.citations import IEC_60034_1, IEC_60068_1, ISO_3408_5
from emaspec.report.display import _g, show
from emaspec.report.model import Requirement, Section
from emaspec.spec import ids

AMBIENT = f"ambient 15 °C to 35 °C ({IEC_60068_1.ref})"
GAIN_UNCERTAINTY = "0.1 dB"
PHASE_UNCERTAINTY = "0.5 deg"
OCTAVE_FRACTION = 0.5  # the frequency points of a band are at most half an octave apart
LOWEST_POINT = 0.1  # [Hz] the lowest frequency point of a band that starts at 0 Hz (a 10 s period)
SAMPLES_PER_TIME = 200  # a step's output is sampled at least this many times within its time bound
SETTLED_PERIODS, MEASURED_PERIODS = 3, 5  # of each frequency point: discarded, then measured

# a spec path in free text: "limits.actuator.max_speed", "dynamics.steps[1]", "mission.profiles"
_PATH = re.compile(
    r"\b(?:dynamics|limits|mission|transmission|endurance|kinematics|thermal|motor|load|actuator|power_electronics)"
    r"(?:\.[A-Za-z_][A-Za-z0-9_]*|\[\d+\])+"
)
_PATH_WORDS = {
    "mission.profiles": "the reduced mission profiles",
    "transmission.dynamic_load_rating": "transmission data of the spec",
}


def frequency_points(low: float, high: float) -> list[float]:
    """The frequency points [Hz] a band from ``low`` to ``high`` is tested at: both ends and points
    spaced geometrically at most half an octave apart (a band from 0 Hz starts at the lower of
    0.1 Hz and a quarter of its upper end: a sine test needs a period that fits in the test)."""
    if high <= 0:
        return [0.0]
    lo = low if low > 0 else min(LOWEST_POINT, high / 4)
    if high <= lo:
        return [high]
    octaves = math.log2(high / lo)
    n = max(2, math.ceil(octaves / OCTAVE_FRACTION - 1e-9))
    return [lo * (high / lo) ** (k / n) for k in range(n + 1)]


def complete(sections: tuple[Section, ...], spec, reduced=None) -> tuple[Section, ...]:
    """``sections`` with every requirement's conditions, acceptance and rationale filled in."""
    reqs = [r for s in sections for x in s.walk() for r in x.requirements]
    ctx = _Context(spec, reduced, reqs)
    where = [x.number for s in sections for x in s.walk() if x.title == "Interfaces and kinematics"]
    ctx.interfaces = f"section {where[0]}" if where and where[0] else "the interfaces section"

    def visit(s: Section) -> Section:
        done = tuple(ctx.complete(r) for r in s.requirements)
        subs = tuple(visit(x) for x in s.subsections)
        return dataclasses.replace(s, requirements=done, subsections=subs)

    return tuple(visit(s) for s in sections)


def cite_reference_model(
    sections: tuple[Section, ...], spec, model_file: str, frames: tuple[str, ...]
) -> tuple[Section, ...]:
    """``sections`` with each dynamic requirement's test conditions naming ``model_file`` as its reference
    model (``render --with-fmu``, emaspec.report.model_attachment): every harmonic band and step
    requirement, and the speed and acceleration limits in ``frames`` (those the model's outputs give:
    its loop's frame, and the other one through its kinematics)."""
    paths = {x.id: x.path for x in ids.requirement_ids(spec)}
    sentence = f"The reference model {model_file} (attached, section 4) gives the expected response to this demand."

    def dynamic(r: Requirement) -> bool:
        path = paths.get(r.id)
        if not path:
            return False
        if path[0] == "dynamics":
            return path[1] in ("harmonic", "steps")
        return path[0] == "limits" and path[1] in frames and path[2] in ("max_speed", "max_acceleration")

    def visit(s: Section) -> Section:
        done = tuple(
            dataclasses.replace(r, conditions=f"{r.conditions} {sentence}".strip()) if dynamic(r) else r
            for r in s.requirements
        )
        return dataclasses.replace(s, requirements=done, subsections=tuple(visit(x) for x in s.subsections))

    return tuple(visit(s) for s in sections)


class _Context:
    def __init__(self, spec, reduced, reqs: list[Requirement]) -> None:
        self.spec, self.reduced = spec, reduced
        self.by_id = {r.id: r for r in reqs}
        self.paths = {x.id: x.path for x in ids.requirement_ids(spec)}
        self.by_path = {x.path: x.id for x in ids.requirement_ids(spec) if x.id in self.by_id}
        self.derived: dict[str, list[str]] = {}
        for r in reqs:
            for parent in r.derived_from:
                self.derived.setdefault(parent, []).append(r.id)
        d = spec.document
        self.issuer = d.organisation if d is not None and d.organisation else ""
        self.interfaces = "the interfaces section"  # where the mechanism is stated, for a test at the hinge

    # ---- the pass ---------------------------------------------------------------------------

    def complete(self, r: Requirement) -> Requirement:
        path = self.paths.get(r.id)
        family = _FAMILIES.get(path[0] if path else "", None)
        conditions, acceptance = (family(self, r, path) if family else None) or _generic(r)
        return dataclasses.replace(
            r,
            conditions=_one_line(conditions),
            acceptance=_one_line(acceptance),
            rationale=self.rationale(r, path),
        )

    def rationale(self, r: Requirement, path) -> str:
        """Why, in one line, with requirement identifiers for spec paths: the builder's rationale
        (its boilerplate made specific), and the requirements derived from this one."""
        text = _one_line(r.rationale)
        better = self._stated_rationale(r, path)
        if better and text in _BOILERPLATE:
            text = better
        who = self.issuer or "the customer"
        text = text.replace("the aircraft maker", who)
        if path and path[0] == "limits" and text.startswith(f"Stated by {who}."):
            why = _LIMIT_WHY.get(path[2], "")
            text = f"Stated by {who}: {why}." + text.removeprefix(f"Stated by {who}.") if why else text
        text = _PATH.sub(lambda m: self.cite(m.group(0)), text)
        # the governing inputs by identifier, where the builder's words do not name them yet
        inputs = [i for i in r.derived_from if i not in text]
        if inputs:
            text += f" Derived from {', '.join(inputs)}."
        children = [c for c in self.derived.get(r.id, []) if c != r.id]
        if children:
            text += f" {', '.join(children)} {'is' if len(children) == 1 else 'are'} derived from it."
        if not text:
            text = "Stated in the requirement spec."
        return text

    def _stated_rationale(self, r: Requirement, path) -> str:
        who = f"Stated by {self.issuer}" if self.issuer else "Stated"
        if path and path[0] == "endurance":
            return (
                f"{who}: the service life the actuator is sized for; the mission's damage and the ratings derived "
                "from it are counted over this life."
            )
        if not path or path[0] != "dynamics":
            return ""
        if path[1] == "harmonic":
            # what a bound guards depends on its side: a least gain or phase is the bandwidth the loop needs, a
            # largest gain the resonance it must not see (a lower bandwidth never breaks a gain maximum)
            why = {
                ("gain", "min"): "a lower gain (less bandwidth) would cost it tracking and stability margin",
                ("gain", "max"): "a higher gain (a resonance peak) would cost it stability margin",
                ("phase", "min"): "more phase lag (less bandwidth) would cost it phase margin",
                ("phase", "max"): "a phase lead beyond it would change the loop the controller was tuned for",
            }[(path[4], path[5])]
            return (
                f"{who} (Bode table, paper 4.1.1): the control loop that commands the actuator is designed for this "
                f"{path[4]} over the band, so {why}."
            )
        if path[-1] == "overshoot":
            return (
                f"{who} (paper 4.1.1): an overshoot beyond it would take the output past its demand by more than "
                "the loop and the structure accept; with the response time it bounds the damping."
            )
        return (
            f"{who} (paper 4.1.1): the 5 % response time of this step; with the others it bounds the natural "
            "frequency and the speed and acceleration the actuator needs (section 3, transient limits)."
        )

    def cite(self, path_text: str) -> str:
        """A spec path as the requirement identifier(s) it names, else in words."""
        if path_text in _PATH_WORDS:
            return _PATH_WORDS[path_text]
        try:
            path = parse_path(path_text)
        except (ValueError, TypeError):
            return path_text
        found = [rid for p, rid in self.by_path.items() if p[: len(path)] == path]
        if found:
            return ", ".join(found)
        return "the stated " + str(path[-1]).replace("_", " ")

    # ---- shared words --------------------------------------------------------------------------

    def dynamics_unit(self) -> str:
        d = self.spec.dynamics
        return "rad" if d.at == "hinge" or self.spec.actuator.motion == "rotary" else "m"

    def where(self) -> str:
        return "surface deflection" if self.spec.dynamics.at == "hinge" else "actuator output"

    def load_words(self) -> str:
        """The load of a dynamic test: none is stated for it, so the output is free."""
        return "output free (no external load beyond the test fixture's)"

    def frame_unit(self, frame: str) -> str:
        return "rad" if frame == "hinge" or self.spec.actuator.motion == "rotary" else "m"

    def test_span(self, frame: str) -> tuple[float, float] | None:
        """The positions a speed or load test runs between: the middle 80 % of the stated travel, else the
        largest stated step (in the dynamics' frame), else None."""
        section = getattr(self.spec.limits, frame) if self.spec.limits else None
        travel = section.travel if section is not None else None
        if travel is not None:
            lo, hi = travel
            mid, half = (lo + hi) / 2, (hi - lo) / 2
            return (mid - 0.8 * half, mid + 0.8 * half)
        d = self.spec.dynamics
        same_frame = d is not None and (d.at == "hinge") == (frame == "hinge")
        if same_frame and d.steps:
            s = max(d.steps, key=lambda s: abs(s.to - s.from_))
            return (s.from_, s.to)
        return None

    def limit_value(self, frame: str, key: str) -> Requirement | None:
        return self.by_id.get(ids.limit_id(self.spec, frame, key))


def _one_line(text: str) -> str:
    """Text on one line; a thin space (the digit group separator) is kept, not made a space."""
    return re.sub(r"[ \t\r\n\f\v]+", " ", str(text)).strip()


_BOILERPLATE = {
    "Closed-loop harmonic performance stated by the aircraft maker (Bode table).",
    "5 % response time (paper 4.1.1).",
    "Step overshoot.",
    "Stated life.",
}
# why a stated transient limit is there (paper section 2: rapid-degradation limits)
_LIMIT_WHY = {
    "max_load": "the largest load the actuator must move in service without rapid degradation (paper section 2)",
    "max_speed": "the largest speed the actuator must reach in service (paper section 2)",
    "max_acceleration": "the largest acceleration the actuator must reach in service (paper section 2)",
    "stall_load": "the load the actuator must hold at zero speed without rapid degradation (paper section 2)",
    "travel": "the travel the installation needs (paper section 2)",
}


# ---- families ----------------------------------------------------------------------------------


def _generic(r: Requirement) -> tuple[str, str]:
    """A requirement of no known family: the criterion its method, quantity, bound and value give."""
    what = r.quantity or "figure the requirement states"
    stated = f"{r.bound} {r.value}".strip() if r.value else "as the requirement states"
    if r.verification == "test":
        return (
            f"As the requirement states; {AMBIENT}.",
            f"The measured {what} is {stated}; measurement uncertainty at most 1 % of the value.",
        )
    if r.verification == "inspection":
        return ("Inspection of the delivered actuator and its documentation.", f"The inspected {what} is {stated}.")
    return (
        "Analysis of the supplier's design, with its parts' catalogue data.",
        f"The supplier's analysis shows the {what} {stated}.",
    )


def _dynamics(ctx: _Context, r: Requirement, path) -> tuple[str, str] | None:
    d = ctx.spec.dynamics
    unit, where = ctx.dynamics_unit(), ctx.where()
    if path[1] == "harmonic":
        h, band = d.harmonic, d.harmonic.bands[path[3]]
        part = path[4]
        points = frequency_points(band.from_, band.to)
        shown = ", ".join(_g(f) for f in points)
        conditions = (
            f"Sine demand of the {where} of amplitude {show(h.amplitude, unit)} about the zero demand, at the "
            f"{len(points)} frequency points {shown} Hz of the band {_g(band.from_)}–{_g(band.to)} Hz (its ends, at "
            f"most half an octave apart); at each, {SETTLED_PERIODS} periods to settle, then {MEASURED_PERIODS} "
            f"periods measured; {ctx.load_words()}; {AMBIENT}."
        )
        if part == "gain":
            figure = "gain (20 log10 of the fundamental of the output over that of the demand)"
            uncertainty = GAIN_UNCERTAINTY
        else:
            figure = "phase (of the fundamental of the output relative to the demand's; negative when it lags)"
            uncertainty = PHASE_UNCERTAINTY
        return conditions, (
            f"The measured {figure} is {r.bound} {r.value} at every frequency point; measurement uncertainty at most "
            f"{uncertainty}."
        )
    if path[1] == "steps":
        s = d.steps[path[2]]
        dt = s.response_time / SAMPLES_PER_TIME
        span = s.to - s.from_
        conditions = (
            f"Step demand of the {where} from {show(s.from_, unit)} to {show(s.to, unit)}, from rest at "
            f"{show(s.from_, unit)}; output sampled at least every {show(dt * 1e3, 'ms')}; three runs; "
            f"{ctx.load_words()}; {AMBIENT}."
        )
        if path[3] == "overshoot":
            peak = s.to + s.overshoot * span
            return conditions, (
                f"In each run the measured overshoot (the output's largest excursion beyond {show(s.to, unit)}, in % "
                f"of the {show(abs(span), unit)} step) is {r.bound} {r.value}: the output never passes "
                f"{show(peak, unit)}; measurement uncertainty at most 0.5 % of the step."
            )
        lo, hi = sorted((s.to - 0.05 * span, s.to + 0.05 * span))
        return conditions, (
            f"In each run the measured 5 % response time (from the demand's step to the output's last entry into "
            f"{show(lo, unit)} to {show(hi, unit)}, never left afterwards) is {r.bound} {r.value}; timing "
            f"uncertainty at most one sample ({show(dt * 1e3, 'ms')})."
        )
    return None


def _limits(ctx: _Context, r: Requirement, path) -> tuple[str, str] | None:
    frame, key = path[1], path[2]
    unit = ctx.frame_unit(frame)
    at = "at the hinge" if frame == "hinge" else "at the actuator output"
    measured = (
        f"measured at the hinge with the mechanism of {ctx.interfaces} (or from the actuator output through its "
        "kinematics)"
        if frame == "hinge"
        else "measured at the actuator output"
    )
    span = ctx.test_span(frame)
    travel = f"from {show(span[0], unit)} to {show(span[1], unit)} and back" if span else "across the travel and back"
    if key == "travel":
        lo_hi = r.si if isinstance(r.si, tuple) else None
        if lo_hi:
            return (
                f"Output free; driven slowly to each end of its travel; {measured}.",
                f"The measured output reaches {show(lo_hi[0], unit)} and {show(lo_hi[1], unit)} (the travel "
                f"{r.value}); measurement uncertainty at most 0.5 % of the travel "
                f"({show(0.005 * abs(lo_hi[1] - lo_hi[0]), unit)}).",
            )
        return (
            f"Output free; driven slowly to each end of its travel; {measured}.",
            f"The measured stroke (end to end) is {r.bound} {r.value}; measurement uncertainty at most 0.5 % of "
            "the value.",
        )
    load = "hinge moment" if frame == "hinge" else "torque" if ctx.spec.actuator.motion == "rotary" else "load"
    if key == "max_speed":
        return (
            f"Position step demand {travel} (a step that saturates the speed); {ctx.load_words()}; {measured}, "
            f"speed as the central difference of the position over 10 ms; {AMBIENT}.",
            f"The measured speed {at} reaches {r.bound} {r.value} in each direction of travel; measurement "
            "uncertainty at most 1 % of the value.",
        )
    if key == "max_acceleration":
        return (
            f"Position step demand {travel}; {ctx.load_words()}; {measured}, acceleration as the second central "
            f"difference of the position over 10 ms; {AMBIENT}.",
            f"The measured acceleration {at} reaches {r.bound} {r.value} in each direction of travel before the "
            "speed saturates; measurement uncertainty at most 2 % of the value.",
        )
    speed = ctx.limit_value(frame, "max_speed")
    if key == "max_load":
        slow = f"at a tenth of {speed.id}'s {speed.value}" if speed is not None and speed.value else "slowly"
        return (
            f"Ramp demand {travel} {slow}, against an opposing {load} of {r.value} from the load bench, pushing and "
            f"then pulling (each sign of the load); {measured}; {AMBIENT}.",
            f"Under the {load} of {r.value} (load uncertainty at most 1 %) the output follows the whole ramp in each "
            "load sign, within 1 % of the travel of its demand, with no stall and no current or thermal cut-back.",
        )
    if key == "stall_load":
        section = getattr(ctx.spec.limits, frame) if ctx.spec.limits else None
        travel_range = section.travel if section is not None else None
        centre = (travel_range[0] + travel_range[1]) / 2 if travel_range else 0.0
        hold = (
            f"{show(0.01 * abs(travel_range[1] - travel_range[0]), unit)} (1 % of the travel)"
            if travel_range
            else "1 % of the travel"
        )
        return (
            f"Demand held at {show(centre, unit)}; an opposing {load} raised to {r.value} in no less than 1 s and held "
            f"10 s, pushing and then pulling; {measured}; {AMBIENT}.",
            f"Under the {load} of {r.value} (load uncertainty at most 1 %) the output stays within {hold} of its "
            "demand in each load sign, and after release the actuator meets its dynamic performance of section 3.",
        )
    return None


def _transmission(ctx: _Context, r: Requirement, path) -> tuple[str, str] | None:
    parent = ctx.by_id.get(r.derived_from[0]) if r.derived_from else None
    load = f"the transient maximum load {parent.value} ({parent.id})" if parent else "the transient maximum load"
    key = path[1]
    if key == "rolling_static_load":
        return (
            f"Analysis of every rolling part in the load path (screw, nut, bearings) under {load}, with the parts' "
            "catalogue ratings.",
            f"The static load rating C_0 of every rolling part in the load path, from its catalogue or its "
            f"calculation, is {r.bound} {r.value}.",
        )
    if key == "buckling_load":
        return (
            f"Analysis of the rod at full extension with the end fixities of its installation, under {load}.",
            f"The calculated buckling load of the rod at full extension (Euler, with the installation's end-fixity "
            f"factor) is {r.bound} {r.value}.",
        )
    if key == "rod_end_max_pressure":
        t = ctx.spec.transmission
        area = f" on a projected bearing area of at least {_g(t.rod_end_area * 1e6)} mm²" if t.rod_end_area else ""
        return (
            f"Analysis of the rod-end bearing under {load}, with its catalogue data.",
            f"The rod-end bearing's allowable contact pressure is {r.bound} {r.value}{area}.",
        )
    return None


def _endurance(ctx: _Context, r: Requirement, path) -> tuple[str, str] | None:
    e = ctx.spec.endurance
    mission = [
        ctx.by_id[i].id
        for i in (ids.mission_id(ctx.spec, "sine"), ids.mission_id(ctx.spec, "step"), ids.dynamic_load_id(ctx.spec))
        if ctx.spec.mission is not None and i in ctx.by_id
    ]
    over = f", with the mission's equivalent profiles and ratings ({', '.join(mission)})" if mission else ""
    law = f"rolling fatigue j = {_g(e.fatigue.j)}, k = {_g(e.fatigue.k)}; wear j = {_g(e.wear.j)}, k = {_g(e.wear.k)}"
    flight = f" of {_g(e.flight_duration / 3600)} h" if e.flight_duration and path[1] == "life_flights" else ""
    return (
        f"Analysis of every part in the load path over {r.value}{flight} ({law}, paper eq 17){over}.",
        f"The supplier's life analysis (L10 at 90 % reliability for the rolling parts, the wear allowance for the "
        f"sliding ones) gives every part in the load path a life of {r.bound} {r.value}.",
    )


def _mission(ctx: _Context, r: Requirement, path) -> tuple[str, str] | None:
    m = ctx.reduced.mission if ctx.reduced is not None else None
    if m is None:
        return None
    pu, lu = ctx.reduced.position_unit, ctx.reduced.load_unit
    plan = f"{r.test_profile.split(',')[0].rsplit('.', 2)[0]}.{bench.PLAN_FILE}" if r.test_profile else ""
    if r.id == ids.dynamic_load_id(ctx.spec) and m.dynamic_load is not None:
        dl = m.dynamic_load
        turns = _g(dl.revolutions) if dl.revolutions else "the life's"  # as the shall sentence writes it
        return (
            f"Analysis of the screw's rolling fatigue ({ISO_3408_5.ref}, L10 at 90 % reliability) under the "
            f"equivalent dynamic load F_RMC = {show(dl.f_rmc, lu)} over {turns} revolutions (the reduced mission "
            "over the life).",
            f"The screw's catalogue basic dynamic load rating C_a ({ISO_3408_5.ref}) is {r.bound} {r.value}: its L10 "
            f"life under F_RMC is then at least the {turns} revolutions.",
        )
    if r.id == ids.mission_id(ctx.spec, "sine"):
        if m.equivalent_two_level is not None:
            tl = m.equivalent_two_level
            levels = "; ".join(
                f"{bench.grouped(bench.cycles_count(x.cycles))} cycles of amplitude {show(x.amplitude, pu)} about "
                f"{show(x.centre, pu)}"
                for x in tl.levels
            )
            cycles = sum(bench.cycles_count(x.cycles) for x in tl.levels)
            what = f"{_g(tl.frequency)} Hz, {levels}, under a constant load of {show(tl.load, lu)}"
            frequency = tl.frequency
        else:
            s = m.equivalent_sine
            cycles = bench.cycles_count(s.cycles)
            what = (
                f"{bench.grouped(cycles)} cycles at {_g(s.frequency)} Hz of amplitude {show(s.amplitude, pu)} about "
                f"{show(s.centre, pu)} under a constant load of {show(s.load, lu)}"
            )
            frequency = s.frequency
        hours = cycles / frequency / 3600
        return (
            f"Play {r.test_profile} as the plan {plan} says: {what}, {_g(hours)} h of running (it may be split in "
            f"blocks, the count carried over); {AMBIENT}.",
            r.acceptance or bench.sine_acceptance(cycles),
        )
    if r.id == ids.mission_id(ctx.spec, "step") and m.equivalent_step is not None:
        st, duty = m.equivalent_step, m.motor
        ambient = (
            f"an ambient of {_g(duty.ambient_temperature - 273.15)} °C, every part at it at the start (from cold)"
            if duty is not None and duty.ambient_temperature is not None
            else f"{AMBIENT}, every part at it at the start (from cold)"
        )
        return (
            f"Play {r.test_profile} as the plan {plan} says: a stall load of {show(st.load, lu)} held for "
            f"{show(st.duration, 's')} at zero speed, then released; {ambient}; the winding temperature by the "
            f"change of its resistance ({IEC_60034_1.ref}), recorded throughout.",
            r.acceptance or bench.step_acceptance(st.duration),
        )
    return None


_FAMILIES = {
    "dynamics": _dynamics,
    "limits": _limits,
    "transmission": _transmission,
    "endurance": _endurance,
    "mission": _mission,
}
