"""Every kernel of a reduction into numba's cache, once after installing: ``python -m emaspec.reduction.warmup``.

numba compiles a kernel the first time a process calls it and keeps the machine code in its
cache (``cache=True``: the ``__pycache__`` beside the source, or NUMBA_CACHE_DIR, or the user's
cache folder when the install is read-only). pip cannot run anything at install, and a cache
cannot be shipped: numba keys it by the source file's time stamp and by the CPU (its name
and features), so a wheel's would be stale or another host's. The first `emaspec reduce`
after an install therefore compiles them all: about 15 s of CPU on a 2-core AMD EPYC (AVX2),
5-7 times a warm run of the example spec (benchmarks/cold_start.py). This command pays that
once, on the host that will run the reductions (each machine of a Dask cluster too): it
reduces two small synthetic flights that go through every stage (the dynamic filter and its
verification's step and sine simulations, the 3-bar at the hinge with phases and the load
model, Parquet and CSV, the damage integrals, rainflow counts, the severe-point fronts past
their prefilter's 10 000 points, the thermal envelope, the power module's junction count), in
a temporary folder, and prints the time it took. Exit 0 once done; 2 when a stage failed (the message says which).
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

SPEC = """\
emaspec: 1
actuator: {id: WARM-01, name: Warm-up actuator, motion: linear}
dynamics:
  at: actuator
  harmonic:
    amplitude: 0.1 mm
    bands:
      - {id: low, from: 0 Hz, to: 1 Hz, gain: {min: -1 dB, max: 1 dB}, phase: {min: -20 deg}}
      - {id: high, from: 1 Hz, to: 3 Hz, gain: {min: -3 dB, max: 2 dB}, phase: {min: -70 deg}}
  steps:
    - {id: small-step, from: 0 mm, to: 0.5 mm, response_time: 0.2 s, overshoot: 5 %}
    - {id: large-step, from: -15 mm, to: 15 mm, response_time: 1.6 s, overshoot: 2 %}
limits:
  hinge: {travel: [-25 deg, 20 deg], max_speed: 45 deg/s, max_load: 1.9 kN*m, max_acceleration: 40 deg/s^2}
  actuator: {max_load: 28 kN, max_speed: 70 mm/s, max_acceleration: 0.08 m/s^2, stall_load: 32 kN,
             travel: [-35 mm, 35 mm]}
motor: {torque_constant: 0.1 N*m/A, max_current: 25 A, rotor_inertia: 1.5e-5 kg*m^2, max_voltage: 270 V,
        peak_torque: 2.5 N*m, nominal_torque: 0.9 N*m, max_speed: 12000 rpm, winding_resistance: 0.5 ohm}
transmission: {screw_pitch: 5 mm, reducer_ratio: 12, efficiency: 90 %, preload: 0 N}
power_electronics: {threshold_voltage: 1 V, on_resistance: 10 mohm, foster_resistances: [0.05 K/W, 0.4 K/W],
                    foster_time_constants: [2 ms, 0.5 s]}
thermal: {model: two_body, time_constant: 15 min, k_R: 0.5, k_C: 0.25, rest_share: 50 %}
endurance: {life_flights: 20, flight_duration: 75 min, fatigue: {j: 3, k: 1}, wear: {j: 1, k: 1}}
kinematics:
  three_bar: {hinge_range: [-25 deg, 20 deg], arm: 80 mm, arm_angle: 90 deg, actuator_pivot: [-350 mm, 40 mm]}
load:
  phases:
    - {name: taxi, k_c: 0.03 N*m/Pa, k_alpha: -0.15 N*m/Pa/rad, k_beta: -0.75 N*m/Pa/rad}
    - {name: take-off, k_c: 0.03 N*m/Pa, k_alpha: -0.15 N*m/Pa/rad, k_beta: -0.75 N*m/Pa/rad}
    - {name: climb, k_c: 0.02 N*m/Pa, k_alpha: -0.10 N*m/Pa/rad, k_beta: -0.62 N*m/Pa/rad}
    - {name: cruise, k_c: 0.02 N*m/Pa, k_alpha: -0.10 N*m/Pa/rad,
       k_beta_table: [[5 kPa, -0.64 N*m/Pa/rad], [15 kPa, -0.55 N*m/Pa/rad]]}
    - {name: descent, k_c: 0.02 N*m/Pa, k_alpha: -0.10 N*m/Pa/rad, k_beta: -0.62 N*m/Pa/rad}
    - {name: approach, k_c: 0.025 N*m/Pa, k_alpha: -0.12 N*m/Pa/rad, k_beta: -0.70 N*m/Pa/rad}
    - {name: landing, k_c: 0.03 N*m/Pa, k_alpha: -0.15 N*m/Pa/rad, k_beta: -0.78 N*m/Pa/rad}
mission:
  profiles:
    - id: parquet-flight
      file: flight.parquet
      count: 10
      at: hinge
      columns: {time: t, position: beta, load: moment, q: q, alpha: alpha, phase: phase}
      units: {time: s, position: deg, load: N*m, q: Pa, alpha: deg}
      adapt: {dynamics: true, load_model: false}
    - id: csv-flight
      file: flight.csv
      count: 10
      at: hinge
      columns: {time: t, position: beta, load: moment, q: q, alpha: alpha, phase: phase}
      units: {time: s, position: deg, load: N*m, q: Pa, alpha: deg}
      adapt: {dynamics: true, load_model: true}
  equivalents: {damage_share: 90 %, sine_frequency: 0.45 Hz, sine_load_share: 50 %, step_phase: cruise}
"""


def warm_up(folder: Path) -> int:
    """Reduce the warm-up spec's two flights in ``folder``; the samples reduced."""
    from emaspec.errors import UsageError
    from emaspec.profile.synth import write_flight
    from emaspec.reduction import reduce_spec
    from emaspec.spec.load import parse_spec

    path = folder / "warmup.yaml"
    path.write_text(SPEC, encoding="utf-8")
    loaded = parse_spec(path)
    if loaded.spec is None:  # pragma: no cover - the spec above is tested to load
        raise UsageError(f"the warm-up spec does not load: {loaded.problems[0]}")
    samples = 0
    for name in ("flight.parquet", "flight.csv"):  # 12 000 samples: past the fronts' prefilter
        samples += write_flight(loaded.spec, folder / name, rate=10.0, seed=7, scale=0.27)
    reduce_spec(loaded.spec, path)
    return samples


def main() -> int:
    from emaspec.errors import EmaspecError

    start = time.perf_counter()
    try:
        with tempfile.TemporaryDirectory(prefix="emaspec-warmup-") as folder:
            samples = warm_up(Path(folder))
    except EmaspecError as exc:
        sys.stderr.write(f"emaspec warm-up: {exc}\n")
        return 2
    print(f"emaspec: numba's cache holds the reduction's kernels ({samples} samples reduced in "
          f"{time.perf_counter() - start:.1f} s)")  # fmt: skip
    return 0


if __name__ == "__main__":
    from emaspec import jit

    jit.skip_blas_check()
    sys.exit(main())
