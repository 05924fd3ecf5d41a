"""HierarchicalStrategy (Algorithm 5) on every backend: strict priorities, robust cascade."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

import wbc.solvers.hierarchical as hierarchical_module
from tests.solvers.conftest import ACCURACY, orthonormal_rows
from wbc.solvers import (
    FINEST_TOLERANCE,
    WARM_START_BACKENDS,
    Constraints,
    HierarchicalStrategy,
    Objective,
    SolverSettings,
)
from wbc.solvers.solution import Solution


def lexicographic_solution(A, b, E0, f0, E1, f1):
    """min ‖E1 x − f1‖ over {A x = b, E0 x = f0} (level 0 feasible), by a null-space basis."""
    constraint = np.vstack([A, E0])
    particular = np.linalg.lstsq(constraint, np.concatenate([b, f0]), rcond=None)[0]
    null = scipy.linalg.null_space(constraint)
    z = np.linalg.lstsq(E1 @ null, f1 - E1 @ particular, rcond=None)[0]
    return particular + null @ z


def equality_problem(rng, n=9):
    """One equality, a feasible 3-row level 0 and a 5-row level 1 spanning the rest."""
    A, b = rng.normal(size=(1, n)), rng.normal(size=1)
    E0, f0 = rng.normal(size=(3, n)), rng.normal(size=3)
    E1, f1 = rng.normal(size=(5, n)), rng.normal(size=5)
    return A, b, E0, f0, E1, f1


def test_level1_is_optimal_in_the_null_space_of_level0(backend, rng):
    A, b, E0, f0, E1, f1 = equality_problem(rng)
    solution = HierarchicalStrategy().solve(
        [[Objective(E0, f0)], [Objective(E1, f1)]], Constraints(9, A=A, b=b),
        SolverSettings(backend))
    assert solution.success, solution.status
    np.testing.assert_allclose(solution.x, lexicographic_solution(A, b, E0, f0, E1, f1),
                               rtol=0, atol=100 * ACCURACY[backend].x)
    assert solution.level_costs[0] < 1e-16  # level 0 is feasible and achieved
    assert [s.equality_rows for s in solution.levels] == [1, 4]


@pytest.mark.parametrize("scale", [0.0, 1.0, 100.0])
def test_feasible_level0_keeps_its_error_whatever_level1_asks(backend, rng, scale):
    """Level 0 reaches its target; any level-1 target leaves its error at 0 (to 1e-8)."""
    n = 10
    constraints = Constraints(n, A=rng.normal(size=(2, n)), b=rng.normal(size=2),
                              G=rng.normal(size=(3, n)), h=np.ones(3), lb=-10 * np.ones(n),
                              ub=10 * np.ones(n))
    level0 = Objective(rng.normal(size=(3, n)), 0.1 * rng.normal(size=3), name="feasible")
    level1 = Objective(rng.normal(size=(6, n)), scale * rng.normal(size=6), name="anything")
    settings = SolverSettings(backend)
    alone = HierarchicalStrategy().solve([[level0]], constraints, settings)
    both = HierarchicalStrategy().solve([[level0], [level1]], constraints, settings)
    assert alone.success and both.success, (alone.status, both.status)
    assert np.abs(level0.error(alone.x)).max() <= 1e-8
    assert np.abs(level0.error(both.x)).max() <= 1e-8
    assert constraints.violation(both.x) <= 1e-8 * 10.0  # ε relative to the data (bounds ±10)


def test_limited_level0_keeps_its_optimal_error(backend, rng):
    """A level-0 task the bounds stop half way keeps exactly its level-0 error below."""
    n = 6
    constraints = Constraints(n, lb=-np.ones(n), ub=np.ones(n))
    reach = Objective(np.eye(2, n), np.array([3.0, 0.5]), name="reach")  # x0 = 3 out of reach
    posture = Objective(np.eye(n), rng.uniform(-2, 2, n), name="posture")
    settings = SolverSettings(backend)
    alone = HierarchicalStrategy().solve([[reach]], constraints, settings)
    both = HierarchicalStrategy().solve([[reach], [posture]], constraints, settings)
    assert alone.success and both.success, (alone.status, both.status)
    np.testing.assert_allclose(reach.error(both.x), reach.error(alone.x), rtol=0, atol=1e-8)
    np.testing.assert_allclose(reach.error(both.x), [-2.0, 0.0], rtol=0,
                               atol=10 * ACCURACY[backend].x)


def test_rank_deficient_stack_works_on_every_backend(backend, rng):
    """Redundant and dependent rows across levels (and in A) are dropped, nothing else changes."""
    n = 9
    A = rng.normal(size=(2, n))
    b = rng.normal(size=2)
    A, b = np.vstack([A, A[0] - 2 * A[1]]), np.append(b, b[0] - 2 * b[1])  # dependent, consistent
    E0, f0 = rng.normal(size=(3, n)), rng.normal(size=3)
    new_rows = rng.normal(size=(2, n))
    E1 = np.vstack([E0, E0[0] + E0[2], new_rows])  # level 0 repeated, a combination, 2 new rows
    f1 = rng.normal(size=6)
    posture = Objective(np.eye(n), rng.normal(size=n), weight=0.5, name="posture")
    levels = [[Objective(E0, f0, name="task")], [Objective(E1, f1, name="redundant")], [posture]]
    solution = HierarchicalStrategy().solve(levels, Constraints(n, A=A, b=b),
                                            SolverSettings(backend))
    assert solution.success, solution.status
    assert [(s.equality_rows, s.dropped_rows) for s in solution.levels] == [(2, 1), (5, 0), (7, 4)]
    assert np.abs(E0 @ solution.x - f0).max() <= 1e-8          # level 0 untouched
    assert np.abs(A @ solution.x - b).max() <= 1e-8            # the dropped row holds too
    # level 1 can only move its two new rows: they are optimal given level 0
    expected = lexicographic_solution(A[:2], b[:2], E0, f0, new_rows, f1[4:])
    np.testing.assert_allclose(new_rows @ solution.x, new_rows @ expected, rtol=0,
                               atol=100 * ACCURACY[backend].x)


def test_levels_determined_above_are_not_solved(rng):
    n = 5
    basis = orthonormal_rows(rng, n)
    levels = [[Objective(basis[:2], np.ones(2))], [Objective(basis[2:], np.zeros(3))],
              [Objective(np.eye(n), 5 * np.ones(n), name="too late")]]
    solution = HierarchicalStrategy().solve(levels, None, SolverSettings("daqp"))
    assert solution.success
    assert solution.levels[2].status == "determined by the levels above"
    assert solution.levels[2].solve_time == 0.0
    np.testing.assert_allclose(solution.x, basis[:2].T @ np.ones(2), rtol=0, atol=1e-10)


def test_failed_lower_level_keeps_the_solution_above(monkeypatch, rng):
    A, b, E0, f0, E1, f1 = equality_problem(rng)
    constraints = Constraints(9, A=A, b=b)
    levels = [[Objective(E0, f0)], [Objective(E1, f1)], [Objective(np.eye(9), np.zeros(9))]]
    settings = SolverSettings("daqp")
    level0 = HierarchicalStrategy().solve(levels[:1], constraints, settings)
    real_solve = hierarchical_module.solve_least_squares
    calls = []

    def fail_second_level(qp, settings, initvals=None):
        calls.append(qp)
        if len(calls) in (2, 3):  # level 1, and level 1 again with its rows moved out
            return _failure(settings)
        return real_solve(qp, settings, initvals)

    monkeypatch.setattr(hierarchical_module, "solve_least_squares", fail_second_level)
    solution = HierarchicalStrategy().solve(levels, constraints, settings)
    assert not solution.success and solution.failed_level == 1 and len(calls) == 3
    assert solution.status == ("level 1 failed: maximum iterations reached; with the rows "
                               "moved out to the point of the levels above: maximum "
                               "iterations reached; x solves levels 0")
    assert solution.levels[1].solve_time == pytest.approx(2e-4)  # both attempts
    assert solution.levels[1].iterations == 14
    np.testing.assert_array_equal(solution.x, level0.x)
    assert [s.success for s in solution.levels] == [True, False]
    assert solution.level_costs[0] == pytest.approx(level0.level_costs[0], abs=1e-20)


def _failure(settings: SolverSettings) -> Solution:
    return Solution(x=None, success=False, status="maximum iterations reached",
                    primal_residual=np.inf, dual_residual=None, objective=None,
                    solve_time=1e-4, backend=settings.backend, iterations=7)


def bounded_problem(rng, n=5):
    """Level 0 pushed onto the row x_0 ≤ 1, level 1 onto x_0 + x_1 ≤ 2 (so x_1 = 1 once
    x_0 = 1 is kept), then x = 0 on a random rotation of the rest."""
    G = np.zeros((2, n))
    G[0, 0], G[1, :2] = 1.0, 1.0
    constraints = Constraints(n, G=G, h=np.array([1.0, 2.0]), lb=-10 * np.ones(n),
                              ub=10 * np.ones(n))
    first, second = np.eye(n)[:1], np.eye(n)[1:2]
    rest = orthonormal_rows(rng, n)
    levels = [[Objective(first, np.array([2.0]))], [Objective(second, np.array([3.0]))],
              [Objective(rest, np.zeros(n))]]
    return constraints, levels


def test_a_level_failed_at_the_point_above_is_solved_again_with_its_rows_moved_out(
        backend, rng, monkeypatch):
    # level 0 ends on its row, within ε of it on either side, and level 1 is held there
    # by E0 x = E0 x0*: a backend may find a set so pinned infeasible by ε (daqp did, on
    # the §3.4.1 sequence). The first attempt at level 1 is made to fail here: the
    # retry, with the rows moved out to contain x0* by ε, must solve it, and its point
    # must meet the constraints as given to the tolerance.
    constraints, levels = bounded_problem(rng)
    settings = SolverSettings(backend, tolerance=FINEST_TOLERANCE[backend])
    above = HierarchicalStrategy().solve(levels[:1], constraints, settings).x
    real_solve = hierarchical_module.solve_least_squares
    blocks = []

    def fail_level_1_once(qp, settings, initvals=None):
        blocks.append(qp.constraints)
        if len(blocks) == 2:
            return _failure(settings)
        return real_solve(qp, settings, initvals)

    monkeypatch.setattr(hierarchical_module, "solve_least_squares", fail_level_1_once)
    solution = HierarchicalStrategy().solve(levels, constraints, settings)
    assert solution.success, solution.status
    assert len(blocks) == 4  # level 0, level 1 failed, level 1 again, level 2
    assert "rows moved out to the point of the levels above" in solution.levels[1].status
    # the made-up failure called no backend; the retry's calls are level 1's
    assert solution.levels[1].stages in ((), (1,), (1, 2))
    assert solution.levels[1].solve_time >= 1e-4  # the failed attempt's time counts too
    retry = blocks[2]
    assert np.all(retry.h >= blocks[1].h) and np.all(retry.G @ above < retry.h)
    np.testing.assert_array_equal(retry.A, blocks[1].A)  # E0 x = E0 x0* is kept
    threshold = settings.primal_threshold(10.0)
    assert constraints.violation(solution.x) <= threshold
    np.testing.assert_allclose(solution.x[:2], [1.0, 1.0], rtol=0, atol=threshold)


def test_a_level_is_not_solved_twice_when_it_succeeds(backend, rng, monkeypatch):
    constraints, levels = bounded_problem(rng)
    real_solve = hierarchical_module.solve_least_squares
    calls = []

    def count(qp, settings, initvals=None):
        calls.append(qp)
        return real_solve(qp, settings, initvals)

    monkeypatch.setattr(hierarchical_module, "solve_least_squares", count)
    solution = HierarchicalStrategy().solve(
        levels, constraints, SolverSettings(backend, tolerance=FINEST_TOLERANCE[backend]))
    assert solution.success, solution.status
    assert len(calls) == 3
    assert not any("moved out" in level.status for level in solution.levels)


def test_infeasible_constraints_fail_at_level0_without_a_point(backend):
    constraints = Constraints(2, A=np.array([[1.0, 1.0]]), b=np.array([5.0]),
                              lb=np.zeros(2), ub=np.ones(2))
    solution = HierarchicalStrategy().solve([[Objective(np.eye(2), np.zeros(2))]], constraints,
                                            SolverSettings(backend))
    assert not solution.success and solution.x is None and solution.failed_level == 0
    assert solution.status.startswith("level 0 failed")


def test_warm_start_reuses_each_level_previous_solution(backend, rng, monkeypatch):
    A, b, E0, f0, E1, f1 = equality_problem(rng)
    constraints = Constraints(9, A=A, b=b, lb=-5 * np.ones(9), ub=5 * np.ones(9))
    levels = [[Objective(E0, f0)], [Objective(E1, f1)]]
    strategy = HierarchicalStrategy()
    settings = SolverSettings(backend)
    first = strategy.solve(levels, constraints, settings)
    guesses = []
    real_solve = hierarchical_module.solve_least_squares

    def spy(qp, settings, initvals=None):
        guesses.append(initvals)
        return real_solve(qp, settings, initvals)

    monkeypatch.setattr(hierarchical_module, "solve_least_squares", spy)
    second = strategy.solve(levels, constraints, settings)
    assert first.success and second.success
    np.testing.assert_allclose(second.x, first.x, rtol=0, atol=10 * ACCURACY[backend].x)
    if backend in WARM_START_BACKENDS:
        assert len(guesses) == 2 and all(g is not None for g in guesses)
        assert not np.array_equal(guesses[0], guesses[1])  # one memory per level
    else:
        assert guesses == [None, None]
    strategy.reset()
    strategy.solve(levels, constraints, settings)
    assert guesses[2:] == [None, None]


def test_only_the_regularisation_gives_the_min_norm_point(backend, rng):
    """No objective (or only empty levels): min ω0² ‖x‖² over A x = b, i.e. x = A⁺ b."""
    n = 6
    A, b = rng.normal(size=(2, n)), rng.normal(size=2)
    for levels in ([], [[]], [[], [Objective(np.zeros((0, n)), np.zeros(0))]]):
        solution = HierarchicalStrategy(regularization=1.0).solve(
            levels, Constraints(n, A=A, b=b), SolverSettings(backend))
        assert solution.success, solution.status
        np.testing.assert_allclose(solution.x, np.linalg.pinv(A) @ b, rtol=0,
                                   atol=10 * ACCURACY[backend].x)
