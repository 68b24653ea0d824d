"""The specified actuator as a model for others' tools: an FMU (FMI 2.0) and a python-control system.

``model_of_file(path)`` checks a spec and builds its :class:`ActuatorModel`;
``emaspec.model.fmu.build_fmu`` writes it as an FMU; :func:`actuator` returns it as a
python-control NonlinearIOSystem (the ``emaspec[model]`` extra).
"""

from emaspec.model.actuator import ActuatorModel, ModelError, build_model, model_of_file

__all__ = ["ActuatorModel", "ModelError", "actuator", "build_model", "model_of_file"]


def actuator(spec, limits: str = "verified", phase: int = 1):
    """The specified actuator of ``spec`` as a control.NonlinearIOSystem (emaspec.model.control.system).

    ``spec``: a spec file's path (checked first), a validated Spec, or an ActuatorModel;
    ``limits``: "verified" or "stated"; ``phase``: the load model's flight phase, 1-based.
    """
    from emaspec.model.control import system
    from emaspec.spec.model import Spec

    if isinstance(spec, ActuatorModel):
        model = spec
    elif isinstance(spec, Spec):
        from emaspec.analyses.dynamics import analyse_dynamics
        from emaspec.analyses.verification import verify_dynamics

        dynamics = analyse_dynamics(spec)
        verification = verify_dynamics(spec, dynamics) if dynamics is not None else None
        model = build_model(spec, dynamics, verification, limits=limits)
    else:
        model = model_of_file(spec, limits)
    return system(model, phase)
