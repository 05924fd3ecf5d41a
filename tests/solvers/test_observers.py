"""Watching the QPs solved inside a block (benchmark test sets are recorded this way)."""

from __future__ import annotations

import numpy as np

from tests.solvers.test_solve_qp import unit_scale_problem
from wbc.solvers import (
    Constraints,
    Objective,
    SolverSettings,
    WeightedStrategy,
    observe_qps,
    observers,
    solve_qp,
)


def test_every_qp_of_a_block_is_seen_and_none_outside(rng):
    seen = []
    problem = unit_scale_problem(rng)
    solve_qp(problem, SolverSettings("daqp"))
    with observe_qps(lambda p, s: seen.append((p.q.copy(), s.backend))):
        solve_qp(problem, SolverSettings("quadprog"))
        strategy = WeightedStrategy()
        constraints = Constraints(3, lb=np.full(3, -1.0), ub=np.full(3, 1.0))
        solution = strategy.solve([[Objective(np.eye(3), np.full(3, 2.0))]], constraints,
                                  SolverSettings("daqp"))
    solve_qp(problem, SolverSettings("daqp"))
    assert seen[0][1] == "quadprog"
    np.testing.assert_array_equal(seen[0][0], problem.q)
    assert solution.success and np.allclose(solution.x, 1.0)  # against its bounds
    assert len(seen) >= 2 and {backend for _, backend in seen[1:]} == {"daqp"}
    assert observers.ACTIVE == ()
