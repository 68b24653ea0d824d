"""The spec's hinge load model (paper 4.2) as a function of the flight phase, for the analyses.

The mission-profile analyses (and `check --deep` on recorded profiles) call
``phase_moment`` with the q, alpha and beta of each sample; the reduction and the
synthetic flight take a :class:`LoadModel` (they are handed it, they do not import the
analyses); fitting recorded data is emaspec.physics.load.fit_hinge_load.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from emaspec.errors import UsageError
from emaspec.physics import load as physics
from emaspec.spec.model import LoadPhase, Spec


def phases(spec: Spec) -> dict[str, LoadPhase]:
    """The spec's load phases by name."""
    return {p.name: p for p in spec.load.phases} if spec.load else {}


def phase_moment(spec: Spec, phase: str, q, alpha, beta):
    """Hinge moment T [N*m] of flight phase ``phase`` at q [Pa], alpha [rad], beta [rad] (paper eq 12).

    k_beta is the phase's constant, or its table k_beta = f(q) interpolated (fig 12).
    """
    known = phases(spec)
    if phase not in known:
        raise UsageError(f'unknown flight phase "{phase}"; phases defined in load.phases: {", ".join(known) or "none"}')
    p = known[phase]
    q = np.asarray(q, dtype=float)
    if p.k_beta_table is not None:
        table = np.array(p.k_beta_table)
        k_beta = physics.kbeta_from_table(q, table[:, 0], table[:, 1])
    else:
        k_beta = p.k_beta
    return physics.hinge_moment(
        q, np.asarray(alpha, dtype=float), np.asarray(beta, dtype=float), p.k_c, p.k_alpha, k_beta
    )


@dataclass(frozen=True)
class LoadModel:
    """The spec's load model (eq 12) by flight phase, as the profile layer is handed it."""

    spec: Spec

    @property
    def phases(self) -> frozenset[str]:
        """The phase names the model has."""
        return frozenset(phases(self.spec))

    def moment(self, phase: str, q, alpha, beta):
        """Hinge moment T [N*m] of ``phase`` at q [Pa], alpha [rad], beta [rad] (paper eq 12)."""
        return phase_moment(self.spec, phase, q, alpha, beta)


def load_model(spec: Spec) -> LoadModel | None:
    """The spec's load model, or None when it has no ``load`` section."""
    return LoadModel(spec) if spec.load else None
