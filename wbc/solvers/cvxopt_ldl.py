"""cvxopt called directly, with its LDLᵀ KKT solver where its default one gives up.

qpsolvers calls ``cvxopt.solvers.qp`` with its default KKT solver ("chol2"), which
factorises P + GᵀG + AᵀA by Cholesky and rejects any problem whose
[P; A; G] looks rank-deficient ("Rank(A) < p or Rank([P; A; G]) < n"): every iCub
QP as the controller states it, where P carries curvature ω0² = 1e-14 in the
directions no task constrains. The ``"ldl"`` KKT solver factorises the whole KKT
matrix [P Aᵀ Gᵀ; A 0 0; G 0 −W²] instead and only needs it to be non-singular, which
the same QPs are. It is also 2.8 times slower on the strategies' QPs (diagonal cost,
no equality: 24.5 against 8.8 ms per iCub step), which "chol2" solves: so "chol2" runs
first and "ldl" solves again whatever it rejects or leaves unfinished.

Bounds are passed as rows of G; an infinite bound is no constraint and is dropped
(qpsolvers would pass it as a row with h = ±inf, which cvxopt cannot handle). The
answer is a :class:`qpsolvers.Solution` with the bound multipliers gathered in
``z_box`` (negative on an active lower bound, positive on an active upper one), so
that :func:`~wbc.solvers.solve_qp` checks it like any other backend's.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import qpsolvers
from qpsolvers.exceptions import ParamError

#: KKT solvers tried in turn: the next one runs when the previous raises or stops short.
KKT_SOLVERS = ("chol2", "ldl")
#: cvxopt.solvers.qp options (``show_progress`` is always False here).
CVXOPT_OPTIONS = frozenset({"abstol", "reltol", "feastol", "maxiters", "refinement", "kktreg"})


def _matrix(array: np.ndarray) -> Any:
    import cvxopt

    return cvxopt.matrix(np.ascontiguousarray(array, dtype=float))


def _bound_rows(lower: np.ndarray | None, upper: np.ndarray | None, n: int
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Indices of the finite lower and upper bounds, and their rows (−I, I) and right-hand sides."""
    lower_index = np.zeros(0, dtype=int) if lower is None else np.flatnonzero(np.isfinite(lower))
    upper_index = np.zeros(0, dtype=int) if upper is None else np.flatnonzero(np.isfinite(upper))
    identity = np.eye(n)
    rows = np.vstack((-identity[lower_index], identity[upper_index]))
    rhs = np.concatenate((-lower[lower_index] if lower is not None else np.zeros(0),
                          upper[upper_index] if upper is not None else np.zeros(0)))
    return lower_index, upper_index, rows, rhs


def solve_with_cvxopt(problem: qpsolvers.Problem, initvals: np.ndarray | None = None,
                      **options: Any) -> qpsolvers.Solution:
    """Solve ``problem`` with ``cvxopt.solvers.qp``, "chol2" then "ldl" (module docstring).

    Args:
        problem: dense QP (min ½ xᵀPx + qᵀx s.t. G x ≤ h, A x = b, lb ≤ x ≤ ub).
        initvals: primal initial guess [(n,)] or None.
        options: cvxopt options (:data:`CVXOPT_OPTIONS`).

    Returns:
        ``found`` when cvxopt reports "optimal"; x and the multipliers whenever it
        returns a point (also on "unknown", for the caller to judge);
        ``extras = {"status", "iterations", "kktsolver"}`` (iterations summed over the
        KKT solvers tried).

    Raises:
        ParamError: an option cvxopt does not know.
        ValueError, ArithmeticError: the last KKT solver's own failure (singular KKT
            matrix, ...).
    """
    from cvxopt import solvers

    unknown = sorted(set(options) - CVXOPT_OPTIONS)
    if unknown:
        raise ParamError(f"unknown cvxopt options {unknown} (known: {sorted(CVXOPT_OPTIONS)})")
    P, q, G, h, A, b, lb, ub = problem.unpack()
    n = q.size
    lower_index, upper_index, box_rows, box_rhs = _bound_rows(lb, ub, n)
    n_ineq = 0 if G is None else G.shape[0]
    if box_rows.shape[0]:
        G = box_rows if G is None else np.vstack((G, box_rows))
        h = box_rhs if h is None else np.concatenate((h, box_rhs))
    arguments: dict[str, Any] = {}
    if G is not None:
        arguments["G"], arguments["h"] = _matrix(G), _matrix(h.reshape(-1, 1))
    if A is not None:
        arguments["A"], arguments["b"] = _matrix(A), _matrix(b.reshape(-1, 1))
    if initvals is not None:
        arguments["initvals"] = {"x": _matrix(np.asarray(initvals, dtype=float).reshape(-1, 1))}
    start = time.perf_counter()
    iterations = 0
    for attempt, kktsolver in enumerate(KKT_SOLVERS, start=1):
        try:
            result = solvers.qp(_matrix(P), _matrix(q.reshape(-1, 1)), kktsolver=kktsolver,
                                options={**options, "show_progress": False}, **arguments)
        except (ValueError, ArithmeticError):
            if attempt == len(KKT_SOLVERS):
                raise
            continue
        iterations += result["iterations"]
        if result["status"] == "optimal":
            break
    solution = qpsolvers.Solution(problem)
    solution.solve_time = time.perf_counter() - start
    solution.extras = {"status": result["status"], "iterations": iterations,
                       "kktsolver": kktsolver}
    solution.found = result["status"] == "optimal"
    if result["x"] is None:
        return solution
    solution.x = np.array(result["x"]).reshape(-1)
    solution.obj = result["primal objective"]
    solution.y = np.array(result["y"]).reshape(-1) if A is not None else np.zeros(0)
    z = np.array(result["z"]).reshape(-1) if G is not None else np.zeros(0)
    solution.z = z[:n_ineq]
    if lb is not None or ub is not None:
        z_box = np.zeros(n)
        box = z[n_ineq:]
        z_box[lower_index] -= box[:lower_index.size]
        z_box[upper_index] += box[lower_index.size:]
        solution.z_box = z_box
    return solution
