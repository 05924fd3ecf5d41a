"""Weighting strategy (Algorithm 6): one QP with every task and the regularisation T0."""

from __future__ import annotations

import dataclasses

from wbc.solvers.build import DEFAULT_REGULARIZATION, cost_matrices, make_problem
from wbc.solvers.constraints import Constraints
from wbc.solvers.equalities import DEFAULT_RANK_TOLERANCE, independent_equalities
from wbc.solvers.settings import SolverSettings
from wbc.solvers.solution import LevelStatistics, Solution
from wbc.solvers.solve import solve_checked_qp
from wbc.solvers.strategy import (
    Levels,
    Strategy,
    check_levels,
    inconsistent_equalities,
    level_costs,
)


class WeightedStrategy(Strategy):
    """Algorithm 6: minimise ½ (Σ_i ω_i² T_i + ω0² T0) subject to every constraint.

    The level index is ignored: priorities come only from the weights ω_i (Eq. 2.48).

    Args:
        regularization: ω0 of T0 = ‖x‖² (cost ω0² ‖x‖²).
        rank_tolerance: dependent equality rows are dropped below this sine.
        remove_dependent_equalities: check A for dependent rows before solving (one
            pivoted QR; some backends, e.g. quadprog and cvxopt, need full row rank).
    """

    def __init__(self, regularization: float = DEFAULT_REGULARIZATION,
                 rank_tolerance: float = DEFAULT_RANK_TOLERANCE,
                 remove_dependent_equalities: bool = True) -> None:
        super().__init__(regularization, rank_tolerance)
        self.remove_dependent_equalities = bool(remove_dependent_equalities)

    def solve(self, levels: Levels, constraints: Constraints | None,
              settings: SolverSettings) -> Solution:
        """Solve the weighted QP; warm-started from the previous call's solution."""
        checked, n = check_levels(levels, constraints)
        objectives = [objective for level in checked for objective in level]
        P, q = cost_matrices(objectives, n, self.regularization)
        c = constraints if constraints is not None else Constraints(n)
        A, b, dropped = c.A, c.b, 0
        if A is not None and self.remove_dependent_equalities:
            reduced = independent_equalities(A, b, self.rank_tolerance)
            failure = inconsistent_equalities(reduced, c, settings)
            if failure is not None:
                return failure
            A, b, dropped = reduced.A, reduced.b, reduced.dropped
        problem = make_problem(P, q, A, b, c.G, c.h, c.lb, c.ub)
        result = solve_checked_qp(problem, settings, self._initial_guess(0, n, settings))
        if result.success and dropped:  # report the residual of the system as given
            result = dataclasses.replace(result, primal_residual=c.violation(result.x))
        statistics = LevelStatistics(
            level=0, success=result.success, status=result.status,
            primal_residual=result.primal_residual, solve_time=result.solve_time,
            iterations=result.iterations, equality_rows=0 if A is None else A.shape[0],
            dropped_rows=dropped)
        if result.success:
            self._remember(0, result.x)
        costs = level_costs(checked, result.x) if result.x is not None else ()
        return dataclasses.replace(result, levels=(statistics,), level_costs=costs,
                                   failed_level=None if result.success else 0)
