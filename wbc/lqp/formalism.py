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
- :class:`ReducedFormalism`: the full formalism's QP without the equation of motion,
  X = P z + t₀ with P an orthonormal basis of the solutions' directions, so that
  ‖X‖² = ‖z‖² + constant: the regularisation T0 = ‖x‖² is the full formalism's (the
  action formalism's ‖χ‖² is not), and the QP is the same as the full formalism's,
  over n_action variables and without its nv equality rows. The controller solves its
  full-formalism QPs so.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import TYPE_CHECKING

import numpy as np
from scipy.linalg.lapack import dpotrf, dtrtri

from wbc.exceptions import ConfigError

if TYPE_CHECKING:
    from wbc.lqp.decision_vector import DecisionVector
    from wbc.model import RobotModel


class Formalism(ABC):
    """X = T x + t, refreshed once per step by :meth:`prepare`."""

    name = ""
    keeps_equation_of_motion = True
    #: x = X: rows need no mapping.
    is_identity = False

    def __init__(self, layout: DecisionVector) -> None:
        self.layout = layout

    @property
    @abstractmethod
    def size(self) -> int:
        """Number of entries of the formalism's variable x."""

    def prepare(self, model: RobotModel) -> None:
        """Compute the map for the model's last update."""

    def eliminated_magnitude(self, model: RobotModel) -> float:
        """Size of the rows the formalism leaves out as the full formalism states them, 0 if none.

        The reduced formalism drops the equation of motion, whose right-hand side sets the
        scale of the full QP's relative tolerances; the strategies keep measuring against it.
        """
        return 0.0

    def fixed_equalities(
        self, lower: np.ndarray, upper: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray] | None:
        """Equality rows over x for the entries of X with lower = upper, if they are not bounds.

        None (the default) when :meth:`map_bounds` keeps them as bounds on x.
        """
        return None

    @abstractmethod
    def map_rows(self, matrix: np.ndarray, vector: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(A, b) over X -> (A T, b − A t) over x."""

    @abstractmethod
    def map_bounds(
        self, lower: np.ndarray, upper: np.ndarray
    ) -> tuple[np.ndarray | None, np.ndarray | None, np.ndarray, np.ndarray]:
        """Bounds on X -> (G, h) extra inequality rows and (lb, ub) on x (None: unbounded)."""

    @abstractmethod
    def recover(self, x: np.ndarray) -> np.ndarray:
        """X = T x + t [layout.size]."""


class FullFormalism(Formalism):
    """x = X: the overabundant dynamic variable, with the equation of motion as a constraint."""

    name = "full"
    is_identity = True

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
        inverse = model.mass_matrix_inverse
        np.matmul(inverse, self.layout.wrench_map(), out=self.acceleration_map)
        np.matmul(inverse, model.nonlinear_effects, out=self.free_acceleration)
        np.negative(self.free_acceleration, out=self.free_acceleration)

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


class ReducedFormalism(Formalism):
    """The full formalism's QP over z ∈ ℝ^{n_action}, without the equation of motion.

    With T = [T_q̈; I], t = [t_q̈; 0] the action formalism's map (q̈ = T_q̈ χ + t_q̈) and
    Rᵀ R = I + T_q̈ᵀ T_q̈ = Tᵀ T (Cholesky), the columns of P = T R⁻¹ are an orthonormal
    basis of the solutions' directions, and

        X = P z + t₀,   t₀ = t − P P ᵀ t,   ‖X‖² = ‖z‖² + ‖t₀‖²,

    maps ℝ^{n_action} one to one onto the solutions of the equation of motion: ω0² ‖z‖²
    is ω0² ‖X‖² up to a constant, so every task, constraint and the regularisation are
    those of the full formalism, and so is the minimiser. A row (a, b) over X becomes
    (a P, b − a t₀) over z; every finite bound on X becomes a row (a row of P), except
    lower = upper (an open contact's force), which becomes an equality
    (:meth:`fixed_equalities`).
    """

    name = "reduced"
    keeps_equation_of_motion = False

    def __init__(self, layout: DecisionVector) -> None:
        super().__init__(layout)
        self.action = ActionFormalism(layout)
        self.basis = np.zeros((layout.size, layout.n_action))  # P
        self.basis[layout.action] = np.eye(layout.n_action)
        self.offset = np.zeros(layout.size)  # t₀

    @property
    def size(self) -> int:
        return self.layout.n_action

    def prepare(self, model: RobotModel) -> None:
        action, layout = self.action, self.layout
        action.prepare(model)
        acceleration_map = action.acceleration_map
        metric = acceleration_map.T @ acceleration_map
        metric.flat[:: metric.shape[0] + 1] += 1.0
        factor, info = dpotrf(metric, lower=0, clean=1, overwrite_a=1)
        if info != 0:
            raise np.linalg.LinAlgError(f"I + T_q̈ᵀ T_q̈ is not positive definite (dpotrf: {info})")
        inverse, info = dtrtri(factor, lower=0, overwrite_c=1)
        if info != 0:
            raise np.linalg.LinAlgError(f"I + T_q̈ᵀ T_q̈ has a singular factor (dtrtri: {info})")
        basis = self.basis
        np.matmul(acceleration_map, inverse, out=basis[layout.acceleration])
        basis[layout.action] = inverse
        offset = self.offset
        offset[layout.acceleration] = action.free_acceleration
        offset[layout.action] = 0.0
        offset -= basis @ (basis.T @ offset)

    def map_rows(self, matrix, vector):
        return matrix @ self.basis, vector - matrix @ self.offset

    def eliminated_magnitude(self, model: RobotModel) -> float:
        """‖n − g‖∞, the right-hand side of the equation of motion's rows (Eq. 2.1)."""
        return float(np.abs(model.nonlinear_effects).max(initial=0.0))

    def map_bounds(self, lower, upper):
        free = lower != upper
        has_upper, has_lower = free & np.isfinite(upper), free & np.isfinite(lower)
        if not (has_upper.any() or has_lower.any()):
            return None, None, None, None
        basis, offset = self.basis, self.offset
        rows = np.concatenate((basis[has_upper], -basis[has_lower]))
        rhs = np.concatenate((upper[has_upper] - offset[has_upper],
                              offset[has_lower] - lower[has_lower]))
        return rows, rhs, None, None

    def fixed_equalities(self, lower, upper):
        fixed = lower == upper
        if not fixed.any():
            return None
        return self.basis[fixed], lower[fixed] - self.offset[fixed]

    def recover(self, x):
        return self.basis @ np.asarray(x, dtype=float) + self.offset


FORMALISMS = {"full": FullFormalism, "action": ActionFormalism, "reduced": ReducedFormalism}


def make_formalism(name: str, layout: DecisionVector) -> Formalism:
    """The formalism called ``name`` (``"full"`` or ``"action"``) over ``layout``."""
    try:
        return FORMALISMS[name](layout)
    except KeyError:
        raise ConfigError(f"formalism must be one of {tuple(FORMALISMS)}, got {name!r}") from None
