"""An ActuatorModel as a python-control NonlinearIOSystem (the ``emaspec[model]`` extra).

The same model as the FMU (emaspec.model.fmu): the fig 7 loop, x' = v,
v' = sat_A(Kv (sat_V(Kp (x* - x)) - v)), Kp = wn / (2 xi), Kv = 2 xi wn, in the frame of
``dynamics.at``, the demand through the kinematics where it is a hinge demand, and the
same outputs (actuator and hinge motion, hinge moment, rod force, motor torque and
current). Continuous and without the end stops (the FMU has them: a clamp after each RK4 step
in Co-Simulation, state events in Model Exchange), so that it linearises.
``linearised()`` is the loop without its limits, wn^2 / (s^2 + 2 xi wn s + wn^2).
"""

from __future__ import annotations

import math

import control
import numpy as np

from emaspec.model.actuator import ActuatorModel
from emaspec.model.fmu import variables
from emaspec.physics import kinematics as kin
from emaspec.physics import load as load_physics


def _sat(x: float, limit: float) -> float:
    return limit if x > limit else (-limit if x < -limit else x)


class ActuatorSystem(control.NonlinearIOSystem):
    """The specified actuator: a NonlinearIOSystem with the model kept (``model``) and its linearisation."""

    model: ActuatorModel

    def linearised(self) -> control.TransferFunction:
        """The unsaturated loop x / x* = wn^2 / (s^2 + 2 xi wn s + wn^2) (paper fig 6), in the loop's frame."""
        wn, xi = self.model.wn.value, self.model.xi.value
        return control.tf([wn * wn], [1.0, 2.0 * xi * wn, wn * wn])


def system(model: ActuatorModel, phase: int = 1) -> ActuatorSystem:
    """The NonlinearIOSystem of ``model``: inputs and outputs named as the FMU's, states loop position and speed.

    ``phase``: the load model's flight phase (1-based), as the FMU's flight_phase parameter.
    """
    vs = variables(model)
    inputs = [v.name for v in vs if v.causality == "input"]
    outputs = [v.name for v in vs if v.causality == "output"]
    kp, kv = model.wn.value / (2.0 * model.xi.value), 2.0 * model.xi.value * model.wn.value
    vm, am = model.speed_limit.value, model.acceleration_limit.value
    k = model.kinematics
    into_actuator = model.demand_frame == "hinge" and model.frame == "actuator"
    index = {name: i for i, name in enumerate(inputs)}
    phase_data = model.load[phase - 1] if model.load else None

    def loop_demand(u) -> float:
        d = float(u[index["demand"]])
        return k.output(d) if into_actuator else d

    def acceleration(x: float, v: float, d: float) -> float:
        return _sat(kv * (_sat(kp * (d - x), vm) - v), am)

    def update(t, state, u, params):
        x, v = float(state[0]), float(state[1])
        return np.array([v, acceleration(x, v, loop_demand(u))])

    def output(t, state, u, params):
        x, v = float(state[0]), float(state[1])
        d = loop_demand(u)
        a = acceleration(x, v, d)
        out: dict[str, float] = {}
        if model.frame == "actuator":
            out.update(actuator_position=x, actuator_speed=v, actuator_acceleration=a)
            if k is not None:
                beta = _inverse(model, x)
                lam, dlam = k.ratio(beta), k.ratio_slope(beta)
                rate, hacc, _ = kin.actuator_to_hinge(lam, dlam, v, a, 0.0)
                out.update(hinge_angle=beta, hinge_rate=float(rate), hinge_acceleration=float(hacc))
                out["actuator_demand"] = d
        else:
            out.update(hinge_angle=x, hinge_rate=v, hinge_acceleration=a)
            if k is not None:
                lam, dlam = k.ratio(x), k.ratio_slope(x)
                motion = kin.hinge_to_actuator(k.output(x), lam, dlam, v, a, 0.0)
                out.update(
                    actuator_position=float(motion.position),
                    actuator_speed=float(motion.speed),
                    actuator_acceleration=float(motion.acceleration),
                )
        if "hinge_moment" in outputs:
            moment = float(u[index["external_hinge_moment"]])
            if phase_data is not None:
                q, alpha = float(u[index["dynamic_pressure"]]), float(u[index["angle_of_attack"]])
                kb = phase_data.k_beta
                if phase_data.table:
                    table = np.array(phase_data.table)
                    kb = float(load_physics.kbeta_from_table(q, table[:, 0], table[:, 1]))
                moment += float(
                    load_physics.hinge_moment(q, alpha, out["hinge_angle"], phase_data.k_c, phase_data.k_alpha, kb)
                )
            out["hinge_moment"] = moment
            if "actuator_force" in outputs:
                out["actuator_force"] = moment / k.ratio(out["hinge_angle"])
        if "motor_torque" in outputs:
            mo = model.motor
            torque = mo.rotor_inertia * out["actuator_acceleration"] / mo.ratio
            if "actuator_force" in out:
                torque += out["actuator_force"] * mo.ratio / mo.efficiency
            out.update(motor_torque=torque, motor_current=torque / mo.torque_constant)
        return np.array([out[name] for name in outputs])

    sys = ActuatorSystem(
        update,
        output,
        inputs=inputs,
        outputs=outputs,
        states=["state_position", "state_speed"],
        name=model.actuator_id,
    )
    sys.model = model
    return sys


def _inverse(model: ActuatorModel, position: float) -> float:
    """Deflection [rad] from the actuator position about neutral [m or rad]: the FMU's kin_inverse."""
    k = model.kinematics
    link = k.linkage
    if link.three_bar is not None:
        b = link.three_bar
        length = position + k.zero
        rho, gamma = math.hypot(b.pivot_x, b.pivot_y), math.atan2(b.pivot_y, b.pivot_x)
        c = min(1.0, max(-1.0, (b.arm * b.arm + rho * rho - length * length) / (2.0 * b.arm * rho)))
        beta = gamma + k.inverse_sign * math.acos(c) - b.arm_angle
    elif link.four_bar is not None:
        beta = float(kin.rocker_angle(link.four_bar, position + k.zero)) - link.rocker_zero
    else:
        return position / link.ratio_value
    return beta - 2.0 * math.pi * round(beta / (2.0 * math.pi))
