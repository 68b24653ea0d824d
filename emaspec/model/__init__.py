"""The specified actuator as a model for others' tools: an FMU (FMI 2.0) and a python-control system.

``model_of_file(path)`` checks a spec and builds its :class:`ActuatorModel`;
``emaspec.model.fmu.build_fmu`` writes it as an FMU; :func:`actuator` returns it as a
python-control NonlinearIOSystem (the ``emaspec[model]`` extra).
"""

from emaspec.model.actuator import ActuatorModel, ModelError, build_model, model_of_file

__all__ = ["ActuatorModel", "ModelError", "actuator", "build_model", "model_of_file"]


def actuator(spec, limits: str = "verified"):
    """The specified actuator of ``spec`` (a path, or an ActuatorModel) as a control.NonlinearIOSystem."""
    from emaspec.model.control import system

    return system(spec if isinstance(spec, ActuatorModel) else model_of_file(spec, limits))
