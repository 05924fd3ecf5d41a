"""Equation of motion as equality rows over X (Eq. 2.1).

    M q̈ + n = g + J_χᵀ χ   ⇔   [M  −J_χᵀ] X = −(n − g)

where n − g is Pinocchio's nonlinear effects (Coriolis, centrifugal and gravity,
``model.nonlinear_effects``) and J_χᵀ = [J_cᵀ Sᵀ]. The action formalism satisfies it
identically by construction (q̈ = M⁻¹(g − n + J_χᵀ χ)) and leaves it out.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from wbc.lqp.constraint import Constraint

if TYPE_CHECKING:
    from wbc.lqp.decision_vector import DecisionVector
    from wbc.model import RobotModel


class EquationOfMotion(Constraint):
    """The dynamics of the robot, nv equality rows (Eq. 2.1)."""

    def __init__(self, name: str = "equation_of_motion") -> None:
        super().__init__(name)
        self._nv = 0

    def bind(self, model: RobotModel, layout: DecisionVector) -> None:
        self._nv = model.nv

    def equality_count(self) -> int:
        return self._nv

    def write_equalities(
        self, model: RobotModel, layout: DecisionVector, matrix: np.ndarray, vector: np.ndarray
    ) -> None:
        matrix[:, layout.acceleration] = model.mass_matrix
        np.negative(layout.wrench_map(), out=matrix[:, layout.action])
        np.negative(model.nonlinear_effects, out=vector)
