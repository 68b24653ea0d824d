"""The equivalent profiles as time series for a test bench, and the plan that says how to play them.

``reduce --test-profiles DIR`` writes them, and ``render`` writes the same bytes beside the
document that cites them (its file names prefixed by the document's stem). Their numbers are
the reduced document's, rounded as it is written (emaspec.reduced.SIGNIFICANT digits),
so a render from ``--reduced`` gives the same files as one that reduces on the way, and the
document's sentences (cycles, load, duration) read the same numbers.

- ``equivalent_sine.csv``: one cycle (201 samples) of position and load, to repeat
  ``repeat`` times (the whole number of cycles the fatigue requirement states);
- ``equivalent_two_level_1.csv``, ``equivalent_two_level_2.csv``: where no sine inside the
  stroke matches the mission's damage band, one cycle of each level of the two-level
  profile, each to repeat its own count (the sine file is then not written: the fatigue
  requirement cites these);
- ``equivalent_step.csv``: the stall step, the load held for its duration then released,
  at 1 s;
- ``test_profiles.yaml``: for each file, the requirement it verifies, the repeat count,
  the units of its columns and its acceptance criterion.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from emaspec import reduced as doc
from emaspec.errors import UsageError
from emaspec.spec.model import MAX_STEP_DURATION

SINE_FILE, STEP_FILE, PLAN_FILE = "equivalent_sine.csv", "equivalent_step.csv", "test_profiles.yaml"
TWO_LEVEL_FILES = ("equivalent_two_level_1.csv", "equivalent_two_level_2.csv")
BENCH_FILES = (SINE_FILE, *TWO_LEVEL_FILES, STEP_FILE, PLAN_FILE)  # every name a bench folder may get
SINE_SAMPLES = 200  # intervals of the one cycle written; the bench repeats it


def _r(x: float) -> float:
    return doc._round(float(x))


def cycles_count(cycles: float) -> int:
    """The whole number of cycles a test plays: the reduced figure as written (6 significant digits)."""
    return round(_r(cycles))


def grouped(n: int) -> str:
    """A whole number with its thousands grouped by a thin space, as the document writes it."""
    return f"{n:,}".replace(",", "\u2009")


# what the bench may deviate from a profile's motion and load: a cube-law damage moves by about 3 x 2 %
PROFILE_TOLERANCE = "2 %"


def sine_acceptance(cycles: int) -> str:
    """The pass/fail criterion of a fatigue-equivalent sine (or two-level) test of ``cycles`` cycles."""
    return (
        f"All {grouped(cycles)} cycles completed, the motion's amplitude and centre and the load within "
        f"±{PROFILE_TOLERANCE} of the stated values throughout (recorded); afterwards the actuator meets the "
        "dynamic performance and transient limits of its specification again, and the inspection of its rolling "
        "parts shows no spalling."
    )


def step_acceptance(duration: float | None = None, winding_limit: float | None = None) -> str:
    """The pass/fail criterion of a thermally equivalent stall step of ``duration`` [s], the winding held to
    ``winding_limit`` [K] where the reduced document states one."""
    shown = grouped(int(duration)) if duration is not None and float(duration).is_integer() else f"{duration:g}"
    held = f"the whole {shown} s" if duration is not None else "the whole step"
    winding = (
        f"the motor winding stays at or below {winding_limit - 273.15:g} °C and every other part within its "
        "temperature rating"
        if winding_limit is not None
        else "the motor winding and every part stay within their temperature ratings"
    )
    return (
        f"The load is held within ±{PROFILE_TOLERANCE} of its stated value for {held} from a cold start; "
        f"{winding} throughout (recorded), with no thermal cut-back."
    )


def winding_limit(document: doc.ReducedDocument) -> float | None:
    """The winding temperature limit the stall step is held to, from the reduced document, or None. [K]"""
    duty = document.mission.motor
    return duty.temperature_limit if duty is not None else None


def requirement_ids(spec) -> dict[str, str]:
    """The identifiers of the requirements the sine and the step verify (emaspec.spec.ids)."""
    from emaspec.spec import ids

    return {"sine": ids.mission_id(spec, "sine"), "step": ids.mission_id(spec, "step")}


def _csv(columns: dict[str, np.ndarray]) -> bytes:
    """A CSV of float columns, each value in its shortest round-trip form (repr): read back, the same floats."""
    names = list(columns)
    rows = zip(*(columns[n].tolist() for n in names), strict=True)
    lines = [",".join(names), *(",".join(repr(float(v)) for v in row) for row in rows)]
    return ("\n".join(lines) + "\n").encode("ascii")


def test_profile_files(document: doc.ReducedDocument, prefix: str = "", spec=None) -> dict:
    """{file name: bytes} of the test profiles of ``document`` (empty when it has no equivalent profile).

    ``prefix`` starts every file name (``render`` uses the document's stem and a dot); with the
    ``spec``, the plan names the requirement each profile verifies.
    """
    import yaml

    m = document.mission
    requirements = requirement_ids(spec) if spec is not None else {}
    if m.equivalent_sine is None and m.equivalent_step is None and m.equivalent_two_level is None:
        return {}
    position, load = document.position_unit, document.load_unit
    plan = {
        "emaspec_test_profiles": 1,
        "source": document.spec["file"],
        "spec_sha256": document.spec.get("sha256"),
        "units": {"t": "s", "position": position, "load": load},
        "profiles": [],
    }
    files: dict[str, bytes] = {}
    if m.equivalent_two_level is not None:
        tl = m.equivalent_two_level
        what = "fatigue-equivalent two-level profile, one cycle"
        for file, level in zip(TWO_LEVEL_FILES, tl.levels, strict=True):
            sine = (tl.frequency, level.centre, level.amplitude, tl.load, level.cycles)
            _sine_file(files, plan, f"{prefix}{file}", *sine, requirements.get("sine"), what)
    elif m.equivalent_sine is not None:
        s = m.equivalent_sine
        sine = (s.frequency, s.centre, s.amplitude, s.load, s.cycles)
        _sine_file(
            files, plan, f"{prefix}{SINE_FILE}", *sine, requirements.get("sine"), "fatigue-equivalent sine, one cycle"
        )
    if m.equivalent_step is not None:
        st = m.equivalent_step
        duration, force = _r(st.duration), _r(st.load)
        if not duration <= MAX_STEP_DURATION:  # stated, it is bounded by the format; from a phase, by the record
            raise UsageError(
                f"the equivalent step lasts {duration:g} s: at 1 s a sample that is more than the"
                f" {MAX_STEP_DURATION:g} rows a test profile holds; state mission.equivalents.step_duration"
            )
        t = np.arange(0.0, math.floor(duration) + 2.0, 1.0)
        name = f"{prefix}{STEP_FILE}"
        files[name] = _csv({"t": t, "position": np.zeros_like(t), "load": np.where(t < duration, force, 0.0)})
        plan["profiles"].append(
            {
                "file": name,
                "requirement": requirements.get("step"),
                "what": f"thermally equivalent stall step, from cold (thermal model: {st.governing_model})",
                "repeat": 1,
                "duration": duration,
                "load": force,
                "acceptance": step_acceptance(duration, winding_limit(document)),
            }
        )
    for p in plan["profiles"]:
        if p["requirement"] is None:
            del p["requirement"]
    text = yaml.safe_dump(plan, sort_keys=False, allow_unicode=True, width=100)
    files[f"{prefix}{PLAN_FILE}"] = text.encode("utf-8")
    return files


def _sine_file(files, plan, name, frequency, centre, amplitude, load, cycles, requirement, what) -> None:
    """One cycle of a sine under a constant load into ``files``, and its entry in ``plan``."""
    frequency, centre, amplitude, force = _r(frequency), _r(centre), _r(amplitude), _r(load)
    t = np.linspace(0.0, 1.0 / frequency, SINE_SAMPLES + 1)
    x = centre + amplitude * np.sin(2 * np.pi * frequency * t)
    files[name] = _csv({"t": t, "position": x, "load": np.full_like(t, force)})
    n = cycles_count(cycles)
    plan["profiles"].append(
        {
            "file": name,
            "requirement": requirement,
            "what": what,
            "repeat": n,
            "frequency": frequency,
            "amplitude": amplitude,
            "centre": centre,
            "load": force,
            "acceptance": sine_acceptance(n),
        }
    )


def write_test_profiles(
    document: doc.ReducedDocument, folder: Path, spec=None, allow_outside: bool | None = None
) -> list[Path]:
    """Write the test profiles of ``document`` in ``folder`` (created if needed), each whole.

    ``allow_outside``: as emaspec.fileio.write_atomic_bytes (a symlink out of the working tree).
    """
    from emaspec.fileio import write_atomic_bytes

    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"{folder}: cannot create: {exc.strerror}") from None
    written = []
    for name, data in test_profile_files(document, "", spec).items():
        write_atomic_bytes(folder / name, data, allow_outside)
        written.append(folder / name)
    return written
