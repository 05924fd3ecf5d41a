"""Hierarchical strategy (Algorithm 5): a cascade of QPs, one per priority level.

Level i minimises ½ (T_i + ω0² T0) subject to the constraints and to E_j x = E_j x_j*
for every level j < i (Eq. 2.46, Algorithm 5), where E_j stacks the rows of level j's
objectives. Three implementation choices keep the cascade robust:

* the right-hand sides are taken at the latest solution x_{i-1}*, which satisfies
  every E_j x = E_j x_j* (j < i) already: the stacked system is then exactly
  consistent, and so is the problem (x_{i-1}* is feasible);
* the point x_{i-1}* meets the inequalities only to its backend's tolerance: it may
  violate a row by up to ε (the second stage of :mod:`wbc.solvers.two_stage` relaxes
  rows by ε). Where the equalities pin a lower level to that point, its QP can then be
  infeasible by that much, and a backend may report it so (daqp did on the §3.4.1
  sequence). A level that fails is solved once more with its inequalities and bounds
  moved out to contain x_{i-1}* with a margin ε (:meth:`Constraints.loosened_to`), and
  its point accepted only if it violates the constraints as given by no more than ε
  accepts. Only on failure: on a feasible set pinched to zero width, the sliver of
  width ε this leaves took piqp hundreds of iterations (flat curvature ε) where the
  set as given took twenty;
* the stacked rows are reduced to an independent set (:class:`RowSpace`): redundant
  or dependent rows, e.g. a task repeated below or a posture task covering a CoM task,
  would otherwise make the equality manifold's basis ill-defined. The
  constraints' own dependent rows are dropped only if their targets agree with the
  kept rows (:func:`independent_equalities`); otherwise the problem is infeasible and
  reported so before any QP is solved.

Each level's QP is stated where its cost is diagonal and solved in two stages
(:mod:`wbc.solvers.least_squares`, :mod:`wbc.solvers.two_stage`), like the weighted
strategy's. When the kept rows reach rank n, x is determined and the remaining levels
are not solved. When a level fails, the cascade stops and returns the solution of the level
above it (``failed_level`` names the failed one).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from wbc.solvers.build import weighted_rows
from wbc.solvers.constraints import Constraints
from wbc.solvers.equalities import RowSpace, independent_equalities
from wbc.solvers.least_squares import state_least_squares
from wbc.solvers.objective import Objective
from wbc.solvers.settings import SolverSettings
from wbc.solvers.solution import LevelStatistics, Solution
from wbc.solvers.strategy import (
    Levels,
    Strategy,
    check_levels,
    inconsistent_equalities,
    level_costs,
)
from wbc.solvers.two_stage import residual_scale, solve_least_squares


def _level_rows(level: list[Objective], n: int) -> np.ndarray:
    """Rows E_i of a level's (weighted, non-empty) objectives [(m_i, n)]."""
    rows = [objective.A for objective in level if objective.weight > 0.0 and objective.m]
    return np.vstack(rows) if rows else np.zeros((0, n))


class HierarchicalStrategy(Strategy):
    """Algorithm 5: strict priorities, level 0 first, one QP per level.

    Within a level, objectives are weighted by their ω (Eq. 2.48); across levels the
    priority is strict. Each level remembers its previous solution for warm start.

    Args:
        regularization: ω0 of T0 = ‖x‖² added to every level (cost ω0² ‖x‖²).
        rank_tolerance: sine below which a stacked equality row counts as dependent.
    """

    def solve(self, levels: Levels, constraints: Constraints | None,
              settings: SolverSettings) -> Solution:
        """Solve the cascade; see the module docstring."""
        checked, n = check_levels(levels, constraints)
        c = (constraints if constraints is not None
             else Constraints(n)).with_fixed_variables_as_equalities()
        space = RowSpace(n, self.rank_tolerance)
        equalities, rhs, dropped = np.zeros((0, n)), np.zeros(0), 0
        if c.A is not None:
            reduced = independent_equalities(c.A, c.b, self.rank_tolerance)
            failure = inconsistent_equalities(reduced, c, settings)
            if failure is not None:
                return failure
            equalities, rhs, dropped = reduced.A, reduced.b, reduced.dropped
            space.add(equalities)
        stages = checked or [[]]
        level_rows = [_level_rows(level, n) for level in stages]
        solvable = [i for i, rows in enumerate(level_rows) if rows.shape[0]]
        if not solvable:  # nothing to optimise but T0: one QP over the constraints
            solvable = [0]
        x: np.ndarray | None = None
        last: Solution | None = None
        statistics: list[LevelStatistics] = []
        failed: int | None = None
        reason = ""
        for i in solvable:
            if space.is_full and x is not None:
                statistics.append(LevelStatistics(
                    level=i, success=True, status="determined by the levels above",
                    primal_residual=0.0, solve_time=0.0, iterations=0,
                    equality_rows=equalities.shape[0], dropped_rows=0))
                continue
            rows, targets = weighted_rows(stages[i], n)
            block = c.with_equalities(equalities if equalities.shape[0] else None,
                                      rhs if equalities.shape[0] else None)
            result = self._solve_level(i, rows, targets, block, settings)
            if not result.success and x is not None:
                result = self._solve_loosened(i, rows, targets, block, c, x, settings, result)
            statistics.append(LevelStatistics(
                level=i, success=result.success, status=result.status,
                primal_residual=result.primal_residual, solve_time=result.solve_time,
                iterations=result.iterations, equality_rows=equalities.shape[0],
                dropped_rows=dropped, stages=result.stages))
            last = result
            if not result.success:
                failed, reason = i, result.status
                break
            x = result.x
            self._remember(i, x)
            rows = level_rows[i]
            kept = space.add(rows)
            dropped = rows.shape[0] - kept.size
            equalities = np.vstack([equalities, rows[kept]])
            rhs = equalities @ x
        return self._report(checked, constraints, settings, x, last, statistics, failed, reason)

    def _solve_level(self, level: int, rows: np.ndarray, targets: np.ndarray,
                     block: Constraints, settings: SolverSettings) -> Solution:
        qp = state_least_squares(rows, targets, self.regularization, block,
                                 self.rank_tolerance, defer_rows=True)
        return solve_least_squares(qp, settings, self._initial_guess(level, block.n, settings))

    def _solve_loosened(self, level: int, rows: np.ndarray, targets: np.ndarray,
                        block: Constraints, constraints: Constraints, above: np.ndarray,
                        settings: SolverSettings, failure: Solution) -> Solution:
        """The level again, its inequalities and bounds moved out to contain the point
        ``above`` of the levels above by ε (module docstring); still a failure if this
        fails too or if its point violates ``constraints`` by more than ε accepts. Times,
        iterations and backend calls count both attempts."""
        loosened = block.loosened_to(above, settings.tolerance)
        result = self._solve_level(level, rows, targets, loosened, settings)
        both = dict(
            solve_time=failure.solve_time + result.solve_time,
            iterations=(None if failure.iterations is None or result.iterations is None
                        else failure.iterations + result.iterations),
            stages=failure.stages + result.stages)
        if result.success:
            violation = constraints.violation(result.x)
            threshold = settings.primal_threshold(residual_scale(constraints, result.x))
            if violation <= threshold:
                return dataclasses.replace(
                    result, primal_residual=violation, **both,
                    status=f"{result.status}; rows moved out to the point of the levels above")
            reason = f"its point violates the constraints by {violation:.3g} > {threshold:.3g}"
        else:
            reason = result.status
        return dataclasses.replace(
            failure, **both,
            status=f"{failure.status}; with the rows moved out to the point of the levels "
                   f"above: {reason}")

    def _report(self, checked: list[list[Objective]], constraints: Constraints | None,
                settings: SolverSettings, x: np.ndarray | None, last: Solution | None,
                statistics: list[LevelStatistics], failed: int | None,
                reason: str) -> Solution:
        solved = [s.level for s in statistics if s.success]
        if failed is None:
            status = f"solved {len(statistics)} level(s)"
        elif x is None:
            status = f"level {failed} failed: {reason}"
        else:
            status = (f"level {failed} failed: {reason}; x solves levels "
                      f"{', '.join(map(str, solved))}")
        iterations = [s.iterations for s in statistics]
        residual = np.inf
        if x is not None:
            residual = constraints.violation(x) if constraints is not None else 0.0
        return Solution(
            x=x,
            success=failed is None and x is not None,
            status=status,
            primal_residual=residual,
            dual_residual=last.dual_residual if last is not None and last.success else None,
            duality_gap=last.duality_gap if last is not None and last.success else None,
            objective=last.objective if last is not None and last.success else None,
            solve_time=sum(s.solve_time for s in statistics),
            backend=settings.backend,
            iterations=None if None in iterations else sum(iterations),
            levels=tuple(statistics),
            level_costs=level_costs(checked, x) if x is not None else (),
            failed_level=failed,
        )
