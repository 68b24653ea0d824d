"""The FMU's kinematic, load and motor outputs against emaspec's own transforms, at 50 deflections.

References: emaspec.analyses.kinematics.Linkage (output, ratio, ratio slope) with
emaspec.physics.kinematics.hinge_to_actuator / actuator_to_hinge, emaspec.analyses.load
.phase_moment (paper eq 12) and paper eq 2 for the motor. The C code evaluates the same
formulas in the same order, so the tolerance is 1e-12 relative (libm's sin, cos, atan2 and
acos may differ from numpy's in the last bit; the 3-bar inverse, acos of a cosine, loses a
few more). The 4-bar's ratio slope is a central difference with h = 1e-5 rad in both
(Linkage.ratio_slope): a last-bit difference of the ratio becomes 1e-16 / 1e-5 = 1e-11 of
it, so the accelerations that carry the slope are compared at 1e-9 there.
"""

from __future__ import annotations

import numpy as np
import pytest

from emaspec.analyses.load import phase_moment
from emaspec.model.control import system
from emaspec.physics import kinematics as kin
from tests.model.conftest import needs_compiler
from tests.model.generated import CASES

pytestmark = needs_compiler

DEFLECTIONS = 50


def _cases(generated, built):
    out = dict(generated)
    out[("aileron",)] = built["aileron"]
    return out


def _close(got, ref, rel=1e-12, scale=1.0):
    assert abs(got - ref) <= rel * max(abs(ref), scale * 1e-3), (got, ref)


@pytest.mark.parametrize("case", [*CASES, ("aileron",)], ids=lambda c: "-".join(map(str, c)))
def test_kinematic_outputs_equal_emaspec_transforms(generated, built, case):
    b = _cases(generated, built)[case]
    m = b.model
    k = m.kinematics
    lo, hi = k.hinge_range
    acc_rel = 1e-9 if k.linkage.kind == "four_bar" else 1e-12
    sysc = system(m)
    cs = b.slave()
    for beta in np.linspace(lo, hi, DEFLECTIONS):
        beta = float(beta)
        lam, dlam = k.ratio(beta), k.ratio_slope(beta)
        if m.frame == "actuator":
            x, v = k.output(beta), 0.3 * lam  # the rod moving at 0.3 rad/s of the hinge
            cs.start(initial_position=x, initial_speed=v, demand=beta)
            d, angle, rate, hacc, a = cs.get(
                "actuator_demand", "hinge_angle", "hinge_rate", "hinge_acceleration", "actuator_acceleration"
            )
            _close(d, k.output(beta))
            assert abs(angle - beta) <= 1e-12
            ref_rate, ref_acc, _ = kin.actuator_to_hinge(lam, dlam, v, a, 0.0)
            _close(rate, float(ref_rate))
            _close(hacc, float(ref_acc), acc_rel)
        else:
            cs.start(initial_position=beta, initial_speed=0.3, demand=beta + 0.01)
            pos, speed, acc, a = cs.get(
                "actuator_position", "actuator_speed", "actuator_acceleration", "hinge_acceleration"
            )
            ref = kin.hinge_to_actuator(k.output(beta), lam, dlam, 0.3, a, 0.0)
            _close(pos, float(ref.position))
            _close(speed, float(ref.speed))
            _close(acc, float(ref.acceleration), acc_rel)
        # the python-control system's outputs at the same state and inputs: the same numbers
        names = [v.name for v in b.md.modelVariables if v.causality == "output"]
        u = [cs.get(v.name)[0] for v in b.md.modelVariables if v.causality == "input"]
        state = cs.get("state_position", "state_speed")
        fmu_out = cs.get(*names)
        ctl = sysc.output(0.0, np.array(state), np.array(u))
        for name, got, ref in zip(names, fmu_out, ctl, strict=True):
            assert got == pytest.approx(ref, rel=acc_rel, abs=1e-15), name
    cs.close()


@pytest.mark.parametrize("case", [c for c in CASES if c[2]] + [("aileron",)], ids=lambda c: "-".join(map(str, c)))
def test_hinge_moment_rod_force_and_motor(generated, built, case):
    """Eq 12 by flight phase (a k_beta(q) table held at its ends), F = T / lam, and eq 2 for the motor."""
    b = _cases(generated, built)[case]
    m = b.model
    k = m.kinematics
    cs = b.slave()
    names = [p.name for p in m.load]
    for phase, name in enumerate(names, start=1):
        for q in (3e3, 7e3, 12e3, 20e3):  # below, inside and above a table's 5-15 kPa
            beta = 0.3 * k.hinge_range[1]
            x = k.output(beta) if m.frame == "actuator" else beta
            cs.start(
                phase=phase,
                initial_position=x,
                demand=beta,
                dynamic_pressure=q,
                angle_of_attack=0.05,
                external_hinge_moment=12.0,
            )
            angle, moment, force = cs.get("hinge_angle", "hinge_moment", "actuator_force")
            ref = float(phase_moment(b.spec, name, q, 0.05, angle)) + 12.0
            _close(moment, ref)
            _close(force, ref / k.ratio(angle))
            if m.motor is not None:
                torque, current, acc = cs.get("motor_torque", "motor_current", "actuator_acceleration")
                mo = m.motor
                # paper eq 2: K_m I = J w' + T_load, w' = a / k, T_load = F k / eta
                ref_torque = mo.rotor_inertia * acc / mo.ratio + force * mo.ratio / mo.efficiency
                _close(torque, ref_torque)
                _close(current, ref_torque / mo.torque_constant)
    cs.close()
