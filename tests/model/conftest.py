"""Shared fixtures of the model tests: the specs' models and FMUs, built once, and a Co-Simulation driver."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

fmpy = pytest.importorskip("fmpy")
pytest.importorskip("control")

from fmpy import extract, read_model_description  # noqa: E402
from fmpy.fmi2 import FMU2Model, FMU2Slave  # noqa: E402

from emaspec.model import model_of_file  # noqa: E402
from emaspec.model.fmu import build_fmu, find_compiler  # noqa: E402
from emaspec.runner import check_file  # noqa: E402

SPECS = Path(__file__).resolve().parents[2] / "specs"
SPEC_NAMES = ("tvc", "aileron")

needs_compiler = pytest.mark.skipif(find_compiler() is None, reason="no C compiler to build the FMU's binary")


class Built:
    """One spec's checked context, model and FMU (archive on disk, extracted once)."""

    def __init__(self, path: Path, folder: Path, limits: str = "verified") -> None:
        report = check_file(path)
        self.ctx = report.context
        self.spec = self.ctx.spec
        self.dynamics = self.ctx.dynamics()
        self.verification = self.ctx.verification()
        self.model = model_of_file(path, limits)
        built = build_fmu(self.model)
        self.fmu = folder / f"{self.model.actuator_id}.fmu"
        self.fmu.write_bytes(built.data)
        self.platforms = built.platforms
        self.md = read_model_description(str(self.fmu))
        self.unzipped = extract(str(self.fmu), str(folder / f"{self.model.actuator_id}.unzipped"))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}

    def slave(self) -> CoSim:
        return CoSim(self)


class CoSim:
    """Drives the FMU in Co-Simulation from t = 0 in steps of dt, as a flight-simulation master would."""

    def __init__(self, built: Built) -> None:
        self.b = built
        md = built.md
        self.fmu = FMU2Slave(
            guid=md.guid,
            unzipDirectory=built.unzipped,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName="t",
        )
        self.fmu.instantiate()
        self.started = False

    def start(self, phase: int | None = None, **values: float) -> None:
        if self.started:
            self.fmu.reset()
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        if phase is not None:
            self.fmu.setInteger([self.b.vr["flight_phase"]], [phase])
        if values:
            self.fmu.setReal([self.b.vr[k] for k in values], list(values.values()))
        self.fmu.exitInitializationMode()
        self.started = True

    def get(self, *names: str) -> list[float]:
        return self.fmu.getReal([self.b.vr[n] for n in names])

    def run(self, n: int, dt: float, name: str = "state_position") -> list[float]:
        """The output ``name`` at t = 0, dt, ... n dt [s] (t_i = i dt exactly, as emaspec's kernels)."""
        vr = [self.b.vr[name]]
        out = [self.fmu.getReal(vr)[0]]
        do, get = self.fmu.doStep, self.fmu.getReal
        for i in range(n):
            do(i * dt, dt)
            out.append(get(vr)[0])
        return out

    def close(self) -> None:
        self.fmu.terminate()
        self.fmu.freeInstance()


@pytest.fixture(scope="session")
def generated(tmp_path_factory):
    """{case: Built} for the generated specs (tests.model.generated.CASES): each linkage, frame and option."""
    from tests.model.generated import CASES, spec_text

    folder = tmp_path_factory.mktemp("generated")
    out = {}
    for case in CASES:
        path = folder / ("_".join(map(str, case)) + ".yaml")
        path.write_text(spec_text(*case))
        out[case] = Built(path, folder)
    return out


@pytest.fixture(scope="session")
def built(tmp_path_factory):
    """{spec name: Built} for the specs under specs/."""
    folder = tmp_path_factory.mktemp("fmus")
    return {name: Built(SPECS / f"{name}.yaml", folder) for name in SPEC_NAMES}


__all__ = ["SPECS", "SPEC_NAMES", "Built", "CoSim", "FMU2Model", "math", "needs_compiler"]
