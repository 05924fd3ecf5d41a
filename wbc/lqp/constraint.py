"""Base of the physical constraints: rows A X = b, G X ≤ h or bounds on X (§2.1).

A constraint says how many equality and inequality rows it has in its current state
(a contact has kinematic rows only when closed) and writes them into views of the
problem's preallocated matrices, which are zero on entry; bounds are tightened in
place. Everything is written once over the dynamic variable X = [q̈, χ] and mapped
to the formalism's variable afterwards (``wbc.lqp.formalism``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from wbc.exceptions import ConfigError

if TYPE_CHECKING:
    from wbc.lqp.decision_vector import DecisionVector
    from wbc.model import RobotModel


class Constraint:
    """What the robot undergoes: some rows over X (override the parts that apply)."""

    def __init__(self, name: str) -> None:
        if not isinstance(name, str) or not name:
            raise ConfigError(f"a constraint needs a non-empty name, got {name!r}")
        self.name = name

    def bind(self, model: RobotModel, layout: DecisionVector) -> None:
        """Resolve names against the model and the layout; raise on unknown ones."""

    def equality_count(self) -> int:
        """Rows of A X = b in the current state."""
        return 0

    def inequality_count(self) -> int:
        """Rows of G X ≤ h in the current state."""
        return 0

    def write_equalities(
        self, model: RobotModel, layout: DecisionVector, matrix: np.ndarray, vector: np.ndarray
    ) -> None:
        """Fill ``matrix`` [k × size] and ``vector`` [k] (zero on entry)."""

    def write_inequalities(
        self, model: RobotModel, layout: DecisionVector, matrix: np.ndarray, vector: np.ndarray
    ) -> None:
        """Fill ``matrix`` [k × size] and ``vector`` [k] (zero on entry)."""

    def tighten_bounds(
        self, model: RobotModel, layout: DecisionVector, lower: np.ndarray, upper: np.ndarray
    ) -> None:
        """Raise ``lower`` / lower ``upper`` [size] in place where this constraint bounds X."""

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r})"
