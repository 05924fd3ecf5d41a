"""Everything wbc knows about each QP backend, in one profile per qpsolvers keyword.

Several backends default to loose tolerances (proxqp, osqp: ≈ 1e-3), so one tolerance
ε is mapped explicitly onto each backend's own stopping criteria:

========  ===========================================================  ==========
backend   options set from ε                                           max_iter
========  ===========================================================  ==========
proxqp    eps_abs = eps_rel = ε, check_duality_gap = True,             max_iter
          eps_duality_gap_abs = eps_duality_gap_rel = ε (g)
osqp      eps_abs = eps_rel = ε, polishing = True,                     max_iter
          polish_refine_iter = 10 (a), raise_error = False
piqp      eps_abs = eps_rel = ε, check_duality_gap = True,             max_iter
          eps_duality_gap_abs = eps_duality_gap_rel = ε
clarabel  tol_gap_abs = tol_gap_rel = tol_feas = ε                     max_iter
cvxopt    abstol = reltol = feastol = ε, refinement = 2 (b, f)         maxiters
daqp      primal_tol = ε, dual_tol = min(ε, 1e-12) (c),                iter_limit
          eta_prox = ε / 100 (d)
quadprog  none: dual active set, exact up to rounding (e)              (none)
========  ===========================================================  ==========

(a) polishing solves the KKT system of the ADMM active set; its default 3 refinement
    steps leave errors ≈ 1e-3 when P has a condition number ≈ 1e6 (weights 1 and 1e-3).
(b) iterative refinement of its KKT solves: without it, cascade levels stop at a gap
    ≈ 1e-6 on a singular KKT matrix. It may still stop a step short of ε ("unknown");
    such a point is accepted only if its KKT residuals meet ε (see ``solve_qp``).
(c) daqp's default; tighter values make it cycle when P is near singular.
(d) stop of its proximal outer loop (used when P is near singular): the default
    leaves errors ≈ 1 in the directions weighted by ω² ≈ 1e-6.
(e) its Cholesky factorisation needs P ≻ 0: a singular P given to ``solve_qp`` fails
    and is reported. The strategies never form P = EᵀE + ω0² I, whose rounding
    dwarfs ω0² on whole-body problems: they state their QPs with a diagonal cost
    (:mod:`wbc.solvers.least_squares`), which every backend factorises exactly, and
    nothing is added to the cost.
(f) called directly (:mod:`wbc.solvers.cvxopt_ldl`): its default KKT solver, the only
    one qpsolvers reaches, rejects the whole-body QPs as rank-deficient; the LDLᵀ one
    solves again whatever it rejects or leaves unfinished.
(g) its infeasibility test (thresholds not settable from Python) declares feasible
    walking QPs "primal infeasible" at ε = 1e-10: 12 of the first 60 steps of the
    bundled walk with spine and pelvis tasks, which then diverged under the fallback.
    Such an answer is solved again with the proximal step ρ = ε (its default 1e-6
    swamps the curvature ε of the flat directions, :mod:`wbc.solvers.two_stage`), and,
    if still "infeasible", with ``primal_infeasibility_solving = True`` (the closest
    feasible point; accepted only if its residuals meet ε, as any answer). The
    closest-feasible answer alone passed or failed the duality-gap check by a margin
    that changed with proxqp's rounding from run to run (1 of 12 runs of the walk's
    first 0.3 s failed a step); with the ρ retry first, 0 of 40. Neither is the
    default: on feasible problems the closest-feasible mode stops at residuals
    ≈ 1.3 ε, and ρ = ε alone, without the closest-feasible retry, left 1-2 failed
    steps in each of those 40 runs.

Adding a backend: one :class:`BackendProfile` in :data:`BACKENDS`, its row in the
table above, and its entries in the test tables (``tests/solvers``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np
import qpsolvers

from wbc.solvers.cvxopt_ldl import solve_with_cvxopt

Reader = Callable[[qpsolvers.Solution], Any]


def _from_info(field: str) -> Reader:
    """Reads ``extras["info"].<field>`` (proxqp, osqp, piqp)."""
    def read(result: qpsolvers.Solution) -> Any:
        info = result.extras.get("info") if isinstance(result.extras, dict) else None
        return getattr(info, field, None)
    return read


def _from_extras(key: str) -> Reader:
    """Reads ``extras[key]`` (clarabel, cvxopt, quadprog)."""
    def read(result: qpsolvers.Solution) -> Any:
        return result.extras.get(key) if isinstance(result.extras, dict) else None
    return read


def _unknown(result: qpsolvers.Solution) -> None:
    return None


@dataclass(frozen=True)
class BackendProfile:
    """How wbc drives one backend.

    Attributes:
        tolerance_options: ε → the backend's options implementing it (table above).
        iteration_limit: name of its iteration-limit option, None if it has none.
        warm_start: it uses a primal initial guess (``initvals``).
        status: reads its status from a qpsolvers Solution (None: unknown).
        iterations: reads its iteration count (None: not reported through qpsolvers).
        adapter: calls the backend directly instead of through
            ``qpsolvers.solve_problem`` (same arguments but the solver keyword, returns
            a ``qpsolvers.Solution``); None for qpsolvers.
    """

    tolerance_options: Callable[[float], dict[str, Any]]
    iteration_limit: str | None
    warm_start: bool
    status: Reader = _unknown
    iterations: Reader = _unknown
    adapter: Callable[..., qpsolvers.Solution] | None = None

    def read_status(self, result: qpsolvers.Solution) -> str | None:
        status = self.status(result)
        return None if status is None else str(status)

    def read_iterations(self, result: qpsolvers.Solution) -> int | None:
        iterations = self.iterations(result)
        return None if iterations is None else int(np.atleast_1d(iterations)[0])


def solve_with_proxqp(problem: qpsolvers.Problem, initvals: np.ndarray | None = None,
                      **options: Any) -> qpsolvers.Solution:
    """proxqp through qpsolvers; a "primal infeasible" answer is solved again with its
    proximal step ρ at the tolerance, then in its closest-feasible mode (note (g))."""
    result = qpsolvers.solve_problem(problem, "proxqp", initvals=initvals, **options)
    retries = []
    if "eps_abs" in options and "rho" not in options:
        retries.append({**options, "rho": options["eps_abs"]})
    retries.append({**options, "primal_infeasibility_solving": True})
    for retry in retries:
        if "PRIMAL_INFEASIBLE" not in str(_from_info("status")(result)):
            break
        result = qpsolvers.solve_problem(problem, "proxqp", initvals=initvals, **retry)
    return result


BACKENDS: Mapping[str, BackendProfile] = MappingProxyType({
    "clarabel": BackendProfile(
        lambda eps: {"tol_gap_abs": eps, "tol_gap_rel": eps, "tol_feas": eps},
        iteration_limit="max_iter", warm_start=False, status=_from_extras("status")),
    "cvxopt": BackendProfile(
        lambda eps: {"abstol": eps, "reltol": eps, "feastol": eps, "refinement": 2},
        iteration_limit="maxiters", warm_start=True, status=_from_extras("status"),
        iterations=_from_extras("iterations"), adapter=solve_with_cvxopt),
    "daqp": BackendProfile(
        lambda eps: {"primal_tol": eps, "dual_tol": min(eps, 1e-12), "eta_prox": 1e-2 * eps},
        iteration_limit="iter_limit", warm_start=True),
    "osqp": BackendProfile(
        lambda eps: {"eps_abs": eps, "eps_rel": eps, "polishing": True,
                     "polish_refine_iter": 10, "raise_error": False},
        iteration_limit="max_iter", warm_start=True, status=_from_info("status"),
        iterations=_from_info("iter")),
    "piqp": BackendProfile(
        lambda eps: {"eps_abs": eps, "eps_rel": eps, "check_duality_gap": True,
                     "eps_duality_gap_abs": eps, "eps_duality_gap_rel": eps},
        iteration_limit="max_iter", warm_start=False, status=_from_info("status"),
        iterations=_from_info("iter")),
    "proxqp": BackendProfile(
        lambda eps: {"eps_abs": eps, "eps_rel": eps, "check_duality_gap": True,
                     "eps_duality_gap_abs": eps, "eps_duality_gap_rel": eps},
        iteration_limit="max_iter", warm_start=True, status=_from_info("status"),
        iterations=_from_info("iter"), adapter=solve_with_proxqp),
    "quadprog": BackendProfile(
        lambda eps: {}, iteration_limit=None, warm_start=False,
        iterations=_from_extras("iterations")),
})
"""Supported backends by qpsolvers keyword."""

#: The finest tolerance ε each backend reaches reliably on whole-body QPs: osqp's ADMM
#: stalls below 1e-9 on the iCub; the others reach 1e-10 (tests and benchmarks use it).
FINEST_TOLERANCE: Mapping[str, float] = MappingProxyType(
    {name: 1e-9 if name == "osqp" else 1e-10 for name in BACKENDS})

SUPPORTED_BACKENDS: tuple[str, ...] = tuple(sorted(BACKENDS))
"""Backends whose tolerances wbc knows how to set."""

TOLERANCE_OPTIONS: Mapping[str, Callable[[float], dict[str, Any]]] = MappingProxyType(
    {name: profile.tolerance_options for name, profile in BACKENDS.items()})
"""Backend keyword → options implementing a tolerance ε."""

WARM_START_BACKENDS: frozenset[str] = frozenset(
    name for name, profile in BACKENDS.items() if profile.warm_start)
"""Backends that use a primal initial guess (``initvals``); the others ignore it."""


def available_backends() -> list[str]:
    """Supported backends installed in this environment, sorted by keyword."""
    installed = set(qpsolvers.available_solvers)
    return [backend for backend in SUPPORTED_BACKENDS if backend in installed]
