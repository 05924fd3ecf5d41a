"""Solving a :class:`~wbc.solvers.least_squares.LeastSquaresQP` in two stages, on any backend.

Stage 1 solves the whole QP over u, with identity curvature on the task directions and
max(ω0², ε) on the flat ones. Its task coordinates are accurate; its flat ones are not,
whichever the backend, once inequalities bind along them: their multipliers are of order
ω0² |x| ≈ 1e-12, below every backend's dual tolerance, so active-set and interior-point
backends alike stop anywhere along them (measured on the iCub: τ differing by up to 75 %
between backends that agree on q̈ to 1e-9). Raising their curvature to the tolerance ε
(when ω0² < ε) keeps the factorisations of the active-set backends away from 1/ω0 ≈ 1e7
(quadprog's residuals reached 4e-7 with it) and moves the task coordinates by at most
ε ‖u_F‖, through the inequalities that bind along both: the accuracy ε asks for anyway.

Stage 2 is the regularisation's own QP, the cost restricted to the flat directions with
the task coordinates fixed, divided by ω0²: min ½ ‖u_F‖² subject to the rows that
involve u_F — a least-norm projection of curvature 1, which every backend solves to its
tolerance. Fixing u_T is exact: at the optimum, the flat part minimises the cost given
the task part. Its rows are relaxed to contain stage 1's point and by ε · max(1, ‖h‖∞),
the accuracy to which ε accepts a residual anyway, so that a feasible set pinched by the
tasks (a contact point at the apex of its friction cone) keeps an interior.

When u = 0 (the minimiser on the equalities) satisfies every row, it solves both stages
exactly and no backend is called: an active-set backend would stop there at its first
iteration, an interior-point one would only approach it.

If stage 2 fails, stage 1's point is returned (it solves the QP to the backend's
tolerance) and the status says so. With ω0 = 0 the QP is only semidefinite: stage 2
picks the least-norm solution, the limit ω0 → 0.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from wbc.solvers.constraints import Constraints
from wbc.solvers.least_squares import LeastSquaresQP
from wbc.solvers.settings import SolverSettings
from wbc.solvers.solution import Solution
from wbc.solvers.solve import solve_checked_qp


UNCONSTRAINED_OPTIMUM = "the unconstrained optimum meets every row"
"""Status of a QP whose minimiser on the equalities already satisfies its inequalities."""


def _failure(settings: SolverSettings, status: str, first: Solution | None = None) -> Solution:
    return Solution(x=None, success=False, status=status, primal_residual=np.inf,
                    dual_residual=None, objective=None,
                    solve_time=0.0 if first is None else first.solve_time,
                    backend=settings.backend,
                    iterations=None if first is None else first.iterations)


def residual_scale(constraints: Constraints, x: np.ndarray) -> float:
    """max(‖x‖∞, ‖b‖∞, ‖A x‖∞, ‖h‖∞, ‖G x‖∞, magnitude): the scale of the primal residual."""
    scale = max(float(np.abs(x).max(initial=0.0)), constraints.magnitude)
    for matrix, vector in ((constraints.A, constraints.b), (constraints.G, constraints.h)):
        if matrix is not None and matrix.shape[0]:
            scale = max(scale, float(np.abs(matrix @ x).max()), float(np.abs(vector).max()))
    return scale


def _check_point(constraints: Constraints, x: np.ndarray) -> tuple[float, float, bool]:
    """(violation, magnitude, inside): ``Constraints.violation``, :func:`residual_scale` and
    whether every inequality and bound holds exactly at ``x``, with one product per block."""
    violation, inside = 0.0, True
    scale = max(float(np.abs(x).max(initial=0.0)), constraints.magnitude)
    if constraints.A is not None and constraints.A.shape[0]:
        Ax = constraints.A @ x
        violation = float(np.abs(Ax - constraints.b).max())
        scale = max(scale, float(np.abs(Ax).max()), float(np.abs(constraints.b).max()))
    if constraints.G is not None and constraints.G.shape[0]:
        Gx = constraints.G @ x
        excess = float((Gx - constraints.h).max())
        inside = excess <= 0.0
        violation = max(violation, excess)
        scale = max(scale, float(np.abs(Gx).max()), float(np.abs(constraints.h).max()))
    for excess in ((constraints.lb - x) if constraints.lb is not None else None,
                   (x - constraints.ub) if constraints.ub is not None else None):
        if excess is not None:
            worst = float(excess.max(initial=-np.inf))
            inside = inside and worst <= 0.0
            violation = max(violation, worst)
    return violation, scale, inside


def _data_magnitude(constraints: Constraints) -> float:
    """max(1, ‖b‖∞, ‖h‖∞, finite |lb|, |ub|, magnitude): the size of the data as given."""
    magnitude = max(1.0, constraints.magnitude)
    for vector in (constraints.b, constraints.h, constraints.lb, constraints.ub):
        if vector is not None and vector.size:
            finite = vector[np.isfinite(vector)]
            magnitude = max(magnitude, float(np.abs(finite).max(initial=0.0)))
    return magnitude


def stage_settings(qp: LeastSquaresQP, settings: SolverSettings) -> SolverSettings:
    """``settings`` with ε scaled so that the backend's relative criteria mean ε as given.

    Moving the origin to the unconstrained optimum x* changes the constraint data to
    h − G x*, larger than h when x* is far from the feasible set: a backend's relative
    criteria, applied to it, would then accept residuals larger than ε relative to the
    problem as given. ε is divided by that growth (never enlarged).
    """
    reduced = max(1.0, float(np.abs(qp.h).max(initial=0.0)))
    growth = reduced / _data_magnitude(qp.constraints)
    if growth <= 1.0:
        return settings
    return dataclasses.replace(settings, tolerance=settings.tolerance / growth)


def _sum(first: int | None, second: int | None) -> int | None:
    return None if first is None or second is None else first + second


def solve_least_squares(qp: LeastSquaresQP, settings: SolverSettings,
                        initvals: np.ndarray | None = None) -> Solution:
    """x* of ``qp`` (module docstring), checked against its constraints as given.

    Args:
        qp: the stated QP.
        settings: backend, tolerance ε, warm start.
        initvals: previous x [(n,)] for warm start (used if the backend takes one).

    Returns:
        A :class:`Solution` over x: success when stage 1 was accepted and x violates
        the constraints by less than ``settings.primal_threshold``; ``dual_residual``
        and ``duality_gap`` are stage 1's (its QP is the whole problem, over u);
        ``objective`` is ½ xᵀPx + qᵀx of the QP as given; times and iterations are summed;
        ``stages`` lists the stage of each backend call ((), (1,) or (1, 2)).
    """
    constraints = qp.constraints
    if constraints.lb is not None and constraints.ub is not None:
        crossed = np.flatnonzero(constraints.lb > constraints.ub)
        if crossed.size:
            return _failure(settings, f"infeasible: lb > ub for variables "
                                      f"{crossed[:10].tolist()}")
    if not qp.rows_stated:
        violation, magnitude, inside = _check_point(constraints, qp.origin)
        if inside:  # u = 0 solves both stages (see below): the rows over u are not needed
            threshold = settings.primal_threshold(magnitude)
            if violation > threshold:
                return dataclasses.replace(
                    _failure(settings, f"{UNCONSTRAINED_OPTIMUM}, but the constraint "
                                       f"violation {violation:.3g} exceeds {threshold:.3g}"),
                    primal_residual=violation)
            x = qp.origin.copy()
            return Solution(x=x, success=True, status=f"{UNCONSTRAINED_OPTIMUM}; no backend called",
                            primal_residual=violation, dual_residual=None, objective=qp.cost(x),
                            solve_time=0.0, backend=settings.backend, iterations=0)
        qp = qp.with_rows()
    threshold = settings.primal_threshold(residual_scale(constraints, qp.origin))
    if qp.constant_violation > threshold:
        return _failure(settings, f"infeasible: a constraint row is constant where the "
                                  f"equalities hold, and violated there by "
                                  f"{qp.constant_violation:.3g}")
    if qp.size == 0 or qp.h.min(initial=np.inf) >= 0.0:
        # u = 0 meets every row: it solves stage 1 (its unconstrained minimiser) and
        # stage 2 (u_F = 0 is the least norm), so no backend is needed
        status = ("determined by the equalities" if qp.size == 0 else
                  f"{UNCONSTRAINED_OPTIMUM}; no backend called")
        first = Solution(x=qp.origin, success=True, status=status, primal_residual=0.0,
                         dual_residual=None, objective=None, solve_time=0.0,
                         backend=settings.backend, iterations=0)
        u = None
    else:
        guess = None
        if initvals is not None and settings.uses_warm_start:
            guess = qp.coordinates(initvals)
        flat_curvature = max(qp.regularization**2, settings.tolerance)
        first = solve_checked_qp(qp.first_stage(flat_curvature), stage_settings(qp, settings),
                                 guess)
        if not first.success:
            return dataclasses.replace(first, x=None, primal_residual=np.inf, objective=None,
                                       stages=(1,))
        u = first.x.copy()
    status, iterations, solve_time = first.status, first.iterations, first.solve_time
    stages: tuple[int, ...] = ()
    if u is not None:
        stages = (1,)
        relaxation = settings.tolerance
        refinement = qp.second_stage(u, relaxation)
        if refinement is not None:
            stages = (1, 2)
            second = solve_checked_qp(refinement, settings,
                                      u[qp.flat] if settings.uses_warm_start else None)
            solve_time += second.solve_time
            iterations = _sum(iterations, second.iterations)
            if second.success:
                u[qp.flat] = second.x
                status = f"{status}; flat directions refined"
            else:
                status = f"{status}; flat directions not refined ({second.status})"
        elif qp.flat.any():
            u[qp.flat] = 0.0  # no row involves them: the least-norm choice is exact
    x = qp.origin.copy() if u is None else qp.point(u)
    residual = constraints.violation(x)
    threshold = settings.primal_threshold(residual_scale(constraints, x))
    if residual > threshold:
        return dataclasses.replace(
            _failure(settings, f"{status}, but the constraint violation {residual:.3g} "
                               f"exceeds {threshold:.3g}", first),
            primal_residual=residual, solve_time=solve_time, iterations=iterations,
            stages=stages)
    return Solution(x=x, success=True, status=status, primal_residual=residual,
                    dual_residual=first.dual_residual, duality_gap=first.duality_gap,
                    objective=qp.cost(x), solve_time=solve_time, backend=settings.backend,
                    iterations=iterations, stages=stages)
