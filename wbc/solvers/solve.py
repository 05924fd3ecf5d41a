"""Solving one QP on any backend, then checking the answer instead of trusting it."""

from __future__ import annotations

import time
import warnings
from collections.abc import Mapping
from typing import Any

import numpy as np
import qpsolvers
from qpsolvers.exceptions import ParamError
from qpsolvers.exceptions import QPError as BackendError
from qpsolvers.warnings import SparseConversionWarning

from wbc.exceptions import DimensionError, NonFiniteError, QPError
from wbc.solvers import observers
from wbc.solvers._checks import as_vector
from wbc.solvers.backends import BACKENDS
from wbc.solvers.kkt import kkt_residuals, primal_residual
from wbc.solvers.settings import RESIDUAL_MARGIN, SolverSettings
from wbc.solvers.solution import Solution


def call_backend(problem: qpsolvers.Problem, backend: str, initvals: np.ndarray | None,
                 options: Mapping[str, Any]) -> qpsolvers.Solution:
    """The backend's answer to ``problem``: its adapter if it has one, else qpsolvers."""
    adapter = BACKENDS[backend].adapter
    if adapter is not None:
        return adapter(problem, initvals=initvals, **options)
    return qpsolvers.solve_problem(problem, backend, initvals=initvals, **options)


def check_problem(problem: qpsolvers.Problem) -> int:
    """Number of variables of ``problem``; raise if a shape is wrong or a value not finite."""
    if not isinstance(problem, qpsolvers.Problem):
        raise QPError(f"solve_qp expects a qpsolvers.Problem, got {type(problem).__name__}")
    if problem.has_sparse:
        raise QPError("QP: dense matrices expected (P, G and A of wbc's QPs are numpy arrays)")
    q = np.asarray(problem.q)
    if q.ndim != 1:
        raise DimensionError(f"QP: q must be a vector, got shape {q.shape}")
    n = q.size
    as_vector(q, "QP", "q", n)
    P = np.asarray(problem.P)
    if P.shape != (n, n):
        raise DimensionError(f"QP: P must have shape ({n}, {n}), got {P.shape}")
    if not np.isfinite(P).all():
        raise NonFiniteError("QP: P has non-finite entries")
    for matrix_name, vector_name in (("A", "b"), ("G", "h")):
        matrix, vector = getattr(problem, matrix_name), getattr(problem, vector_name)
        if (matrix is None) != (vector is None):
            raise QPError(f"QP: {matrix_name} and {vector_name} must be given together")
        if matrix is None:
            continue
        matrix = np.asarray(matrix)
        if matrix.ndim != 2 or matrix.shape[1] != n:
            raise DimensionError(f"QP: {matrix_name} must have shape (m, {n}), "
                                 f"got {matrix.shape}")
        if not np.isfinite(matrix).all():
            raise NonFiniteError(f"QP: {matrix_name} has non-finite entries")
        as_vector(vector, "QP", vector_name, matrix.shape[0])
    if problem.lb is not None:
        as_vector(problem.lb, "QP", "lb", n, allow="lower")
    if problem.ub is not None:
        as_vector(problem.ub, "QP", "ub", n, allow="upper")
    return n


def _failure(settings: SolverSettings, status: str, solve_time: float = 0.0,
             iterations: int | None = None, residual: float = np.inf) -> Solution:
    return Solution(x=None, success=False, status=status, primal_residual=residual,
                    dual_residual=None, objective=None, solve_time=solve_time,
                    backend=settings.backend, iterations=iterations)


def _array(value: object) -> np.ndarray | None:
    return None if value is None else np.asarray(value, dtype=float).reshape(-1)


def solve_qp(problem: qpsolvers.Problem, settings: SolverSettings,
             initvals: np.ndarray | None = None) -> Solution:
    """Solve ``problem`` with ``settings.backend`` and check the answer.

    The backend's options come from ``settings`` (tolerance mapping, iteration limit,
    raw options). ``initvals`` is passed only when ``settings.warm_start`` and the
    backend uses an initial guess. The solution is accepted (``success``) when x is
    finite, its primal residual is below ``settings.primal_threshold`` and either the
    backend reports it optimal or, when it stopped short (cvxopt's "unknown", osqp's
    "solved inaccurate", ...), its KKT residuals (:mod:`wbc.solvers.kkt`) meet the
    tolerance. A failed or infeasible solve never raises: it returns ``success=False``
    with the reason in ``status``.

    Raises:
        DimensionError, NonFiniteError: malformed problem data.
        QPError: the backend rejected the options given in ``settings``.
    """
    if not isinstance(settings, SolverSettings):
        raise QPError(f"settings must be SolverSettings, got {type(settings).__name__}")
    n = check_problem(problem)
    if initvals is not None and settings.uses_warm_start:
        initvals = as_vector(initvals, "solve_qp", "initvals", n)
    return solve_checked_qp(problem, settings, initvals)


def solve_checked_qp(problem: qpsolvers.Problem, settings: SolverSettings,
                     initvals: np.ndarray | None = None) -> Solution:
    """:func:`solve_qp` for a problem known to be well formed (built from checked blocks)."""
    if observers.ACTIVE:
        observers.notify(problem, settings)
    n = problem.q.size
    if problem.lb is not None and problem.ub is not None:
        crossed = np.flatnonzero(problem.lb > problem.ub)
        if crossed.size:
            return _failure(settings, f"infeasible: lb > ub for variables {crossed[:10].tolist()}")
    guess = initvals if settings.uses_warm_start else None
    backend = settings.backend
    profile = BACKENDS[backend]
    caught: list[warnings.WarningMessage] = []
    start = time.perf_counter()
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            warnings.simplefilter("ignore", SparseConversionWarning)  # dense by design
            result = call_backend(problem, backend, guess, settings.backend_options)
    except ParamError as exc:
        raise QPError(f"{backend} rejected the options {dict(settings.backend_options)}: "
                      f"{exc}") from exc
    except (TypeError, AttributeError) as exc:
        raise QPError(f"{backend} rejected the options {dict(settings.backend_options)}: "
                      f"{exc}") from exc
    except (BackendError, ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
        return _failure(settings, f"{backend} failed: {type(exc).__name__}: {exc}",
                        time.perf_counter() - start)
    solve_time = time.perf_counter() - start
    status = profile.read_status(result) or ("solved" if result.found else "no solution found")
    notes = "; ".join(dict.fromkeys(str(w.message) for w in caught))
    if notes:
        status = f"{status} ({notes})"
    iterations = profile.read_iterations(result)
    x = None if result.x is None else np.asarray(result.x, dtype=float).reshape(-1)
    if x is None or x.shape != (n,) or not np.isfinite(x).all():
        return _failure(settings, f"{backend}: {status}" if not result.found else
                        f"{backend} reported {status} but returned no finite x",
                        solve_time, iterations)
    kkt = kkt_residuals(problem, x, _array(result.y), _array(result.z), _array(result.z_box))
    residual, scale = ((kkt.primal, kkt.primal_scale) if kkt is not None
                       else primal_residual(problem, x))
    if not result.found:
        # Not certified by the backend (e.g. cvxopt stopping on a singular KKT matrix
        # one step short of ε): accept the point only if its KKT residuals prove it.
        if kkt is None or not kkt.within(settings.tolerance, RESIDUAL_MARGIN):
            return _failure(settings, f"{backend}: {status}", solve_time, iterations, residual)
        status = (f"{status}; accepted on KKT residuals (primal {kkt.primal:.2g}, "
                  f"dual {kkt.dual:.2g}, gap {kkt.gap:.2g})")
    threshold = settings.primal_threshold(scale)
    if residual > threshold:
        return _failure(settings, f"{backend} reported {status} but the primal residual "
                        f"{residual:.3g} exceeds {threshold:.3g}", solve_time, iterations,
                        residual)
    return Solution(
        x=x, success=True, status=status, primal_residual=residual,
        dual_residual=None if kkt is None else kkt.dual,
        duality_gap=None if kkt is None else kkt.gap,
        objective=float(0.5 * x @ (problem.P @ x) + problem.q @ x),
        solve_time=solve_time, backend=backend, iterations=iterations,
    )
