"""A weighted least-squares objective: one task term of the LQP cost (Eqs. 2.13, 2.48)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wbc.exceptions import NonFiniteError, QPError
from wbc.solvers._checks import as_matrix, as_vector


@dataclass(frozen=True, eq=False)
class Objective:
    """Cost ω² ‖A x − b‖² of one task (Eq. 2.13 with the weight of Eq. 2.48).

    ``A`` is the task matrix (already multiplied by K_N K_H) and ``b`` its target,
    so that T = ‖A x − b‖² is the thesis's task function T_i (Algorithm 5) and
    ``weight`` is ω_i.

    Attributes:
        A: task matrix [(m, n)].
        b: task target [(m,)].
        weight: ω ≥ 0, the cost is ω² ‖A x − b‖² [dimensionless].
        name: label used in error messages and statistics.
    """

    A: np.ndarray
    b: np.ndarray
    weight: float = 1.0
    name: str = ""

    def __post_init__(self) -> None:
        owner = self.label
        matrix = as_matrix(self.A, owner, "A", None)
        target = as_vector(self.b, owner, "b", matrix.shape[0])
        try:
            weight = float(self.weight)
        except (TypeError, ValueError) as exc:
            raise QPError(f"{owner}: weight must be a number, got {self.weight!r}") from exc
        if not math.isfinite(weight):
            raise NonFiniteError(f"{owner}: weight must be finite, got {weight}")
        if weight < 0.0:
            raise QPError(f"{owner}: weight must be ≥ 0, got {weight}")
        object.__setattr__(self, "A", matrix)
        object.__setattr__(self, "b", target)
        object.__setattr__(self, "weight", weight)

    @property
    def label(self) -> str:
        """How error messages name this objective."""
        return f"objective {self.name!r}" if self.name else "objective"

    @property
    def n(self) -> int:
        """Number of optimisation variables the objective acts on."""
        return self.A.shape[1]

    @property
    def m(self) -> int:
        """Number of task rows."""
        return self.A.shape[0]

    def error(self, x: np.ndarray) -> np.ndarray:
        """Task error A x − b [(m,)] (unweighted)."""
        return self.A @ x - self.b

    def cost(self, x: np.ndarray) -> float:
        """ω² ‖A x − b‖² at ``x``."""
        e = self.error(x)
        return self.weight**2 * float(e @ e)
