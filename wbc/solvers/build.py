"""Assembling the canonical QP of Eq. 2.45 from weighted objectives and constraints.

The cost of a set of objectives (A_k, b_k, ω_k) and of the regularisation task
T0 = ‖x‖² with weight ω0 (Eqs. 2.46-2.48) is

    ½ (Σ_k ω_k² ‖A_k x − b_k‖² + ω0² ‖x‖²) = ½ xᵀ P x + qᵀ x + r,

    P = Σ_k ω_k² A_kᵀ A_k + ω0² I,   q = −Σ_k ω_k² A_kᵀ b_k,   r = ½ Σ_k ω_k² ‖b_k‖²,

i.e. Eq. 2.47 with E, f the stacked weighted rows (qpsolvers' sign convention for q,
the factor ½ of Eq. 2.45 applied to the whole cost; r is dropped).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import qpsolvers

from wbc.exceptions import DimensionError, NonFiniteError, QPError
from wbc.solvers.constraints import Constraints
from wbc.solvers.objective import Objective

DEFAULT_REGULARIZATION = 1e-7
"""ω0, weight of the regularisation task T0 = ‖x‖² (cost ω0² ‖x‖²)."""


def check_regularization(regularization: float) -> float:
    """ω0 as a float ≥ 0, or raise."""
    try:
        value = float(regularization)
    except (TypeError, ValueError) as exc:
        raise QPError(f"regularization ω0 must be a number, got {regularization!r}") from exc
    if not math.isfinite(value):
        raise NonFiniteError(f"regularization ω0 must be finite, got {value}")
    if value < 0.0:
        raise QPError(f"regularization ω0 must be ≥ 0, got {value}")
    return value


def weighted_rows(objectives: Sequence[Objective], n: int) -> tuple[np.ndarray, np.ndarray]:
    """E [(m, n)] and f [(m,)]: the rows ω A and targets ω b of the objectives (Eq. 2.48)."""
    for objective in objectives:
        if not isinstance(objective, Objective):
            raise QPError(f"expected an Objective, got {type(objective).__name__}")
        if objective.n != n:
            raise DimensionError(f"{objective.label}: A has {objective.n} columns, "
                                 f"the QP has n = {n} variables")
    weighted = [objective for objective in objectives if objective.weight > 0.0 and objective.m]
    if not weighted:
        return np.zeros((0, n)), np.zeros(0)
    return (np.vstack([objective.weight * objective.A for objective in weighted]),
            np.concatenate([objective.weight * objective.b for objective in weighted]))


def cost_matrices(objectives: Sequence[Objective], n: int,
                  regularization: float) -> tuple[np.ndarray, np.ndarray]:
    """P [(n, n)] and q [(n,)] of ½ (Σ ω² ‖A x − b‖² + ω0² ‖x‖²) (module docstring).

    The weighted rows are stacked once, so P = Eᵀ E is one symmetric product.
    """
    E, f = weighted_rows(objectives, n)
    P = E.T @ E
    q = -(E.T @ f)
    P.flat[:: n + 1] += regularization**2
    return P, q


def make_problem(P: np.ndarray, q: np.ndarray, A: np.ndarray | None, b: np.ndarray | None,
                 G: np.ndarray | None, h: np.ndarray | None, lb: np.ndarray | None,
                 ub: np.ndarray | None) -> qpsolvers.Problem:
    """A qpsolvers Problem, with empty constraint blocks given as None."""
    if A is not None and A.shape[0] == 0:
        A = b = None
    if G is not None and G.shape[0] == 0:
        G = h = None
    return qpsolvers.Problem(P, q, G, h, A, b, lb, ub)


def build_qp(objectives: Sequence[Objective], constraints: Constraints | None = None,
             regularization: float = DEFAULT_REGULARIZATION) -> qpsolvers.Problem:
    """The QP min ½ (Σ ω² ‖A x − b‖² + ω0² ‖x‖²) s.t. the constraints (Eqs. 2.45-2.48).

    Args:
        objectives: weighted objectives, all over the same n variables.
        constraints: A x = b, G x ≤ h, lb ≤ x ≤ ub; None for an unconstrained QP.
        regularization: ω0 of the regularisation task T0 = ‖x‖² (cost ω0² ‖x‖²).

    Returns:
        ``qpsolvers.Problem(P, q, G, h, A, b, lb, ub)`` with dense matrices; bounds
        stay bounds (not G rows).
    """
    objectives = list(objectives)
    if constraints is not None and not isinstance(constraints, Constraints):
        raise QPError(f"constraints must be a Constraints block or None, "
                      f"got {type(constraints).__name__}")
    if constraints is not None:
        n = constraints.n
    elif objectives:
        n = objectives[0].n
    else:
        raise QPError("build_qp needs at least one objective or a Constraints block to know n")
    P, q = cost_matrices(objectives, n, check_regularization(regularization))
    if constraints is None:
        return qpsolvers.Problem(P, q)
    return make_problem(P, q, constraints.A, constraints.b, constraints.G, constraints.h,
                        constraints.lb, constraints.ub)
