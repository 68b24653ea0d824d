"""Rules and findings. Importing the package registers every rule."""

from emaspec.checks import (  # noqa: F401  (registers the rules)
    architecture_rules,
    component_rules,
    dynamics_rules,
    kinematics_rules,
    life_rules,
    mission_rules,
    motor_rules,
    reduction_rules,
    spec_rules,
    thermal_rules,
    transmission_rules,
)
from emaspec.checks.findings import Finding
from emaspec.checks.registry import RULES, Rule

__all__ = ["RULES", "Finding", "Rule"]
