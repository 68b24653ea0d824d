"""Benchmark: the exported FMU's cost (issue 21). Not a test: run by hand from the repository root.

    python benchmarks/fmu_speed.py [--spec specs/aileron.yaml] [--steps 1000000] [--hour 3600]

Three figures, each against its target:
- the model's own cost per 1 ms fmi2DoStep (with one fmi2SetReal of the demand and one
  fmi2GetReal of every output, as a master does each step), timed in C by a small harness
  compiled beside the FMU's source with the same flags: target 1 us;
- one simulated hour at 1 kHz through fmpy.simulate_fmu (Co-Simulation, one output
  recorded): target 10 s of wall time;
- ``export`` of the spec: building the model (check and time-domain verification) and
  rendering the sources, target 1 s, then the compile, reported apart.
Prints a line per figure and the CPU model and SIMD level (/proc/cpuinfo). Exit 0 if every
target is met, 1 if not.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HARNESS = r"""
#include <stdio.h>
#include <stdlib.h>
#include <math.h>
#include <time.h>
#include "fmi2Functions.h"
#include "%(source)s"

static void logger(fmi2ComponentEnvironment e, fmi2String n, fmi2Status s, fmi2String c, fmi2String m, ...) {
    (void)e; (void)n; (void)s; (void)c; fprintf(stderr, "%%s\n", m);
}
static void *alloc(size_t n, size_t s) { return calloc(n, s); }

int main(int argc, char **argv) {
    long steps = argc > 1 ? atol(argv[1]) : 1000000;
    fmi2CallbackFunctions cb = {logger, alloc, free, NULL, NULL};
    fmi2Component c = fmi2Instantiate("bench", fmi2CoSimulation, MODEL_GUID, "", &cb, fmi2False, fmi2False);
    if (!c) return 2;
    fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
    fmi2EnterInitializationMode(c);
    fmi2ExitInitializationMode(c);
    fmi2ValueReference in = VR_DEMAND, outs[N_REAL];
    size_t n_out = 0;
    for (fmi2ValueReference v = 0; v < N_REAL; v++) outs[n_out++] = v;
    double values[N_REAL], sink = 0.0, h = 1e-3;
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (long i = 0; i < steps; i++) {
        double t = i * h, demand = 0.1 * sin(6.0 * t);  /* a 1 Hz, 0.1 rad demand: the limits act at times */
        fmi2SetReal(c, &in, 1, &demand);
        fmi2DoStep(c, t, h, fmi2True);
        fmi2GetReal(c, outs, n_out, values);
        sink += values[n_out - 1];
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double ns = ((t1.tv_sec - t0.tv_sec) * 1e9 + (t1.tv_nsec - t0.tv_nsec)) / steps;
    printf("%%.1f %%g\n", ns, sink);
    fmi2FreeInstance(c);
    return 0;
}
"""


def cpu() -> tuple[str, str]:
    """The CPU model and the widest SIMD level its flags show (/proc/cpuinfo)."""
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        return "unknown", "unknown"
    model = next((line.split(":", 1)[1].strip() for line in text.splitlines() if line.startswith("model name")), "?")
    flags = set(next((line.split(":", 1)[1].split() for line in text.splitlines() if line.startswith("flags")), []))
    level = next((f for f in ("avx512f", "avx2", "avx", "sse4_2", "sse2") if f in flags), "none")
    return model, level


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--spec", default="specs/aileron.yaml")
    parser.add_argument("--steps", type=int, default=1_000_000, help="fmi2DoStep calls the C harness times")
    parser.add_argument("--hour", type=float, default=3600.0, help="simulated seconds through fmpy")
    parser.add_argument("--runs", type=int, default=3)
    args = parser.parse_args()

    import fmpy

    from emaspec.model import model_of_file
    from emaspec.model.fmu import (
        CFLAGS,
        build_fmu,
        find_compiler,
        fmi_headers,
        identifier_of,
        render_sources,
        variables,
    )

    model, level = cpu()
    print(f"cpu: {model}, SIMD {level}")
    ok = True

    t0 = time.perf_counter()
    m = model_of_file(args.spec)
    cold = time.perf_counter() - t0
    t0 = time.perf_counter()
    m = model_of_file(args.spec)  # warm: the kernels loaded, as in a process that exports several specs
    t1 = time.perf_counter()
    files = render_sources(m)
    t2 = time.perf_counter()
    built = build_fmu(m)
    t3 = time.perf_counter()
    export = t2 - t0
    print(
        f"export: model {t1 - t0:.3f} s (cold process {cold:.3f} s) + sources {t2 - t1:.4f} s = {export:.3f} s "
        f"(target 1 s); compile and zip {t3 - t2:.3f} s"
    )
    ok &= export <= 1.0

    compiler, headers = find_compiler(), fmi_headers()
    ident = identifier_of(m)
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / f"{ident}.c"
        src.write_bytes(files[f"sources/{ident}.c"])
        harness = Path(tmp) / "harness.c"
        harness.write_text(HARNESS % {"source": src.name})
        exe = Path(tmp) / "harness"
        flags = [f for f in CFLAGS if f not in ("-shared", "-fPIC")]
        subprocess.run([compiler, *flags, f"-I{headers}", f"-I{tmp}", "-o", str(exe), str(harness), "-lm"], check=True)
        per_step = []
        for _ in range(args.runs):
            out = subprocess.run([str(exe), str(args.steps)], check=True, capture_output=True, text=True).stdout
            per_step.append(float(out.split()[0]))
        ns = statistics.median(per_step)
        print(
            f"fmi2DoStep + SetReal + GetReal(all): {ns:.1f} ns per 1 ms step, median of {args.runs} x "
            f"{args.steps} (target 1000 ns)"
        )
        ok &= ns <= 1000.0

        first = next(v.name for v in variables(m) if v.causality == "output")
        fmu = Path(tmp) / f"{ident}.fmu"
        fmu.write_bytes(built.data)
        # fmpy's master is Python: each communication step costs it tens of us, whatever the model.
        # (a) the model at 1 kHz, fmpy communicating every 0.1 s (internal_step 1 ms: 100 RK4 steps a doStep)
        t0 = time.perf_counter()
        result = fmpy.simulate_fmu(
            str(fmu),
            fmi_type="CoSimulation",
            stop_time=args.hour,
            step_size=0.1,
            output_interval=0.1,
            output=[first],
            validate=False,
            start_values={"internal_step": 1e-3},
        )
        wall = time.perf_counter() - t0
        print(
            f"fmpy, model at 1 kHz, communication 0.1 s: {args.hour:g} s ({len(result)} samples) in {wall:.2f} s"
            " (target 10 s)"
        )
        ok &= wall <= 10.0
        # (b) fmpy communicating at 1 kHz itself, over a minute, scaled to the hour
        span = 60.0
        t0 = time.perf_counter()
        fmpy.simulate_fmu(
            str(fmu),
            fmi_type="CoSimulation",
            stop_time=span,
            step_size=1e-3,
            output_interval=1e-3,
            output=[first],
            validate=False,
        )
        wall = time.perf_counter() - t0
        print(
            f"fmpy, communication at 1 kHz: {span:g} s in {wall:.2f} s, {wall / span * 1e3:.0f} us a step:"
            f" the hour in about {wall * 3600 / span:.0f} s (fmpy's Python master, not the model)"
        )
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
