"""Problem formalisms: the dynamic variable X = [q̈, χ] or the action variable χ alone (§2.3.2).

Every task and constraint is written once over X. A formalism is an affine map
X = T x + t from its own variable x:

- :class:`FullFormalism` (the thesis's ``'dgvel chi'``): x = X, T = I, t = 0; the
  equation of motion stays an equality constraint.
- :class:`ActionFormalism` (``'chi'``): x = χ and q̈ = M⁻¹(g − n + J_χᵀ χ), i.e.

      T = [M⁻¹ J_χᵀ ; I],   t = [M⁻¹ (g − n) ; 0];

  a term (A, b) over X becomes (A T, b − A t) over χ (Eqs. 2.37-2.38), bounds on
  q̈ become inequality rows and bounds on χ stay bounds. The equation of motion
  is satisfied identically and is left out.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import TYPE_CHECKING

import numpy as np
import scipy.linalg

from wbc.exceptions import ConfigError

if TYPE_CHECKING:
    from wbc.lqp.decision_vector import DecisionVector
    from wbc.model import RobotModel


class Formalism(ABC):
    """X = T x + t, refreshed once per step by :meth:`prepare`."""

    name = ""
    keeps_equation_of_motion = True

    def __init__(self, layout: DecisionVector) -> None:
        self.layout = layout

    @property
    @abstractmethod
    def size(self) -> int:
        """Number of entries of the formalism's variable x."""

    def prepare(self, model: RobotModel) -> None:
        """Compute the map for the model's last update."""

    @abstractmethod
    def map_rows(self, matrix: np.ndarray, vector: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(A, b) over X -> (A T, b − A t) over x."""

    @abstractmethod
    def map_bounds(
        self, lower: np.ndarray, upper: np.ndarray
    ) -> tuple[np.ndarray | None, np.ndarray | None, np.ndarray, np.ndarray]:
        """Bounds on X -> (G, h) extra inequality rows and (lb, ub) on x."""

    @abstractmethod
    def recover(self, x: np.ndarray) -> np.ndarray:
        """X = T x + t [layout.size]."""


class FullFormalism(Formalism):
    """x = X: the overabundant dynamic variable, with the equation of motion as a constraint."""

    name = "full"

    @property
    def size(self) -> int:
        return self.layout.size

    def map_rows(self, matrix, vector):
        return matrix, vector

    def map_bounds(self, lower, upper):
        return None, None, lower, upper

    def recover(self, x):
        return np.asarray(x, dtype=float).copy()


class ActionFormalism(Formalism):
    """x = χ = [w_c, τ]; q̈ eliminated through the equation of motion (Eqs. 2.37-2.38)."""

    name = "action"
    keeps_equation_of_motion = False

    def __init__(self, layout: DecisionVector) -> None:
        super().__init__(layout)
        self.acceleration_map = np.zeros((layout.nv, layout.n_action))  # M⁻¹ J_χᵀ
        self.free_acceleration = np.zeros(layout.nv)  # M⁻¹ (g − n)

    @property
    def size(self) -> int:
        return self.layout.n_action

    def prepare(self, model: RobotModel) -> None:
        factor = scipy.linalg.cho_factor(model.mass_matrix, lower=True, check_finite=False)
        self.acceleration_map[:] = scipy.linalg.cho_solve(factor, self.layout.wrench_map(),
                                                          check_finite=False)
        self.free_acceleration[:] = scipy.linalg.cho_solve(
            factor, -model.nonlinear_effects, check_finite=False)

    def map_rows(self, matrix, vector):
        acceleration_part = matrix[:, self.layout.acceleration]
        mapped = acceleration_part @ self.acceleration_map + matrix[:, self.layout.action]
        return mapped, vector - acceleration_part @ self.free_acceleration

    def map_bounds(self, lower, upper):
        acceleration = self.layout.acceleration
        low, high = lower[acceleration], upper[acceleration]
        has_upper, has_lower = np.isfinite(high), np.isfinite(low)
        rows = np.vstack((self.acceleration_map[has_upper], -self.acceleration_map[has_lower]))
        rhs = np.concatenate((high[has_upper] - self.free_acceleration[has_upper],
                              self.free_acceleration[has_lower] - low[has_lower]))
        action = self.layout.action
        if rows.shape[0] == 0:
            return None, None, lower[action].copy(), upper[action].copy()
        return rows, rhs, lower[action].copy(), upper[action].copy()

    def recover(self, x):
        x = np.asarray(x, dtype=float)
        out = np.empty(self.layout.size)
        out[self.layout.acceleration] = self.acceleration_map @ x + self.free_acceleration
        out[self.layout.action] = x
        return out


FORMALISMS = {"full": FullFormalism, "action": ActionFormalism}


def make_formalism(name: str, layout: DecisionVector) -> Formalism:
    """The formalism called ``name`` (``"full"`` or ``"action"``) over ``layout``."""
    try:
        return FORMALISMS[name](layout)
    except KeyError:
        raise ConfigError(f"formalism must be one of {tuple(FORMALISMS)}, got {name!r}") from None
