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


class Interaction(Constraint):
    """A contact or closure: a wrench in X that is free when closed and zero when open.

    Opening and closing keeps the decision vector's layout (the wrench columns stay);
    an open interaction bounds its wrench to 0 (§2.3.6.2).
    """

    wrench_size: int

    def __init__(self, name: str, closed: bool = True) -> None:
        super().__init__(name)
        self.closed = bool(closed)

    def open(self) -> None:
        self.closed = False

    def close(self) -> None:
        self.closed = True

    def tighten_bounds(
        self, model: RobotModel, layout: DecisionVector, lower: np.ndarray, upper: np.ndarray
    ) -> None:
        """An open interaction transmits no wrench: w = 0."""
        if not self.closed:
            columns = layout.wrench(self.name)
            lower[columns] = 0.0
            upper[columns] = 0.0
