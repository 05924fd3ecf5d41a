"""Weighting strategy (Algorithm 6): one QP with every task and the regularisation T0."""

from __future__ import annotations

import dataclasses

from wbc.solvers.build import weighted_rows
from wbc.solvers.constraints import Constraints
from wbc.solvers.equalities import equality_manifold
from wbc.solvers.least_squares import state_least_squares
from wbc.solvers.settings import SolverSettings
from wbc.solvers.solution import LevelStatistics, Solution
from wbc.solvers.strategy import (
    Levels,
    Strategy,
    check_levels,
    inconsistent_equalities,
    level_costs,
)
from wbc.solvers.two_stage import solve_least_squares


class WeightedStrategy(Strategy):
    """Algorithm 6: minimise ½ (Σ_i ω_i² T_i + ω0² T0) subject to every constraint.

    The level index is ignored: priorities come only from the weights ω_i (Eq. 2.48).
    Variables whose bounds coincide join the equalities, the dependent equality rows
    are dropped (after checking that their targets agree), then the QP is stated where
    its cost is diagonal and solved in two stages (:mod:`wbc.solvers.least_squares`,
    :mod:`wbc.solvers.two_stage`).

    Args:
        regularization: ω0 of T0 = ‖x‖² (cost ω0² ‖x‖²).
        rank_tolerance: dependent equality rows, and task directions, are dropped below
            this sine (relative singular value).
    """

    def solve(self, levels: Levels, constraints: Constraints | None,
              settings: SolverSettings) -> Solution:
        """Solve the weighted QP; warm-started from the previous call's solution."""
        checked, n = check_levels(levels, constraints)
        rows, targets = weighted_rows([o for level in checked for o in level], n)
        c = constraints if constraints is not None else Constraints(n)
        fixed = c.with_fixed_variables_as_equalities()
        reduced_block, dropped, manifold = fixed, 0, None
        if fixed.A is not None:
            reduced, particular, null = equality_manifold(fixed.A, fixed.b, self.rank_tolerance)
            failure = inconsistent_equalities(reduced, fixed, settings)
            if failure is not None:
                return failure
            manifold = (particular, null)
            if reduced.dropped:
                dropped = reduced.dropped
                reduced_block = fixed.with_equalities(reduced.A, reduced.b)
        qp = state_least_squares(rows, targets, self.regularization, reduced_block,
                                 self.rank_tolerance, manifold=manifold, defer_rows=True)
        result = solve_least_squares(qp, settings, self._initial_guess(0, n, settings))
        residual = result.primal_residual
        if result.success and dropped:  # report the residual of the system as given
            residual = c.violation(result.x)
        statistics = LevelStatistics(
            level=0, success=result.success, status=result.status,
            primal_residual=residual, solve_time=result.solve_time,
            iterations=result.iterations, equality_rows=reduced_block.n_eq,
            dropped_rows=dropped, stages=result.stages)
        if result.success:
            self._remember(0, result.x)
        costs = level_costs(checked, result.x) if result.x is not None else ()
        return dataclasses.replace(result, primal_residual=residual, levels=(statistics,),
                                   level_costs=costs,
                                   failed_level=None if result.success else 0)
