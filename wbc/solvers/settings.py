"""Which QP backend runs, and how precisely: one tolerance mapped onto each backend's options.

Every backend is reached through ``qpsolvers`` under its own keyword. Several default
to loose tolerances (proxqp, osqp: ≈ 1e-3), so :class:`SolverSettings` maps its one
``tolerance`` ε explicitly onto each backend's own stopping criteria:

========  ===========================================================  ==========
backend   options set from ε                                           max_iter
========  ===========================================================  ==========
proxqp    eps_abs = eps_rel = ε, check_duality_gap = True,             max_iter
          eps_duality_gap_abs = eps_duality_gap_rel = ε
osqp      eps_abs = eps_rel = ε, polishing = True,                     max_iter
          polish_refine_iter = 10 (a), raise_error = False
piqp      eps_abs = eps_rel = ε, check_duality_gap = True,             max_iter
          eps_duality_gap_abs = eps_duality_gap_rel = ε
clarabel  tol_gap_abs = tol_gap_rel = tol_feas = ε                     max_iter
cvxopt    abstol = reltol = feastol = ε, refinement = 2 (b, e)         maxiters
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
(e) they factorise P unregularised (quadprog's Cholesky needs P ≻ 0, cvxopt's KKT
    matrix turns singular): :func:`~wbc.solvers.solve_qp` adds 1e-12 · max diag(P)
    to the diagonal (``wbc.solvers.solve.DEFINITE_COST_FLOOR``).

ε also sets the primal-residual threshold that decides whether a returned point is
accepted (see :attr:`SolverSettings.max_primal_residual`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import qpsolvers

from wbc.exceptions import QPError, UnknownBackendError


def _proxqp(tolerance: float) -> dict[str, Any]:
    return {"eps_abs": tolerance, "eps_rel": tolerance, "check_duality_gap": True,
            "eps_duality_gap_abs": tolerance, "eps_duality_gap_rel": tolerance}


def _osqp(tolerance: float) -> dict[str, Any]:
    return {"eps_abs": tolerance, "eps_rel": tolerance, "polishing": True,
            "polish_refine_iter": 10, "raise_error": False}


def _piqp(tolerance: float) -> dict[str, Any]:
    return {"eps_abs": tolerance, "eps_rel": tolerance, "check_duality_gap": True,
            "eps_duality_gap_abs": tolerance, "eps_duality_gap_rel": tolerance}


def _clarabel(tolerance: float) -> dict[str, Any]:
    return {"tol_gap_abs": tolerance, "tol_gap_rel": tolerance, "tol_feas": tolerance}


def _cvxopt(tolerance: float) -> dict[str, Any]:
    return {"abstol": tolerance, "reltol": tolerance, "feastol": tolerance, "refinement": 2}


def _daqp(tolerance: float) -> dict[str, Any]:
    return {"primal_tol": tolerance, "dual_tol": min(tolerance, 1e-12),
            "eta_prox": 1e-2 * tolerance}


def _quadprog(tolerance: float) -> dict[str, Any]:
    return {}


TOLERANCE_OPTIONS: Mapping[str, Callable[[float], dict[str, Any]]] = MappingProxyType({
    "clarabel": _clarabel,
    "cvxopt": _cvxopt,
    "daqp": _daqp,
    "osqp": _osqp,
    "piqp": _piqp,
    "proxqp": _proxqp,
    "quadprog": _quadprog,
})
"""Backend keyword → options implementing a tolerance ε (the table above)."""

ITERATION_LIMIT_OPTION: Mapping[str, str | None] = MappingProxyType({
    "clarabel": "max_iter",
    "cvxopt": "maxiters",
    "daqp": "iter_limit",
    "osqp": "max_iter",
    "piqp": "max_iter",
    "proxqp": "max_iter",
    "quadprog": None,
})
"""Backend keyword → name of its iteration-limit option (None: it has none)."""

WARM_START_BACKENDS: frozenset[str] = frozenset({"cvxopt", "daqp", "osqp", "proxqp"})
"""Backends that use a primal initial guess (``initvals``); the others ignore it."""

SUPPORTED_BACKENDS: tuple[str, ...] = tuple(sorted(TOLERANCE_OPTIONS))
"""Backends whose tolerances wbc knows how to set."""

RESIDUAL_MARGIN = 10.0
"""Accepted primal residual, in units of ε × the problem's scale (see SolverSettings)."""


def available_backends() -> list[str]:
    """Supported backends installed in this environment, sorted by keyword."""
    installed = set(qpsolvers.available_solvers)
    return [backend for backend in SUPPORTED_BACKENDS if backend in installed]


@dataclass(frozen=True)
class SolverSettings:
    """Backend, precision and warm start of the QPs.

    Attributes:
        backend: qpsolvers keyword of the backend ("daqp", "proxqp", "quadprog", ...).
        tolerance: ε, mapped onto the backend's own primal, dual and gap tolerances
            (module table) [same unit as the constraints' residuals].
        max_iter: iteration limit of the backend, None for its default.
        warm_start: pass the previous solution as initial guess to the backends
            that use one (:data:`WARM_START_BACKENDS`).
        options: extra backend options passed as they are (they override the mapped ones).
        max_primal_residual: largest accepted primal residual; None (default) derives it
            from ε as ``RESIDUAL_MARGIN · ε · max(1, ‖x‖∞, ‖b‖∞, ‖A x‖∞, ‖h‖∞, ‖G x‖∞)``.
    """

    backend: str
    tolerance: float = 1e-8
    max_iter: int | None = None
    warm_start: bool = True
    options: Mapping[str, Any] = field(default_factory=dict)
    max_primal_residual: float | None = None

    def __post_init__(self) -> None:
        installed = available_backends()
        if self.backend not in installed:
            error = UnknownBackendError("QP backend", str(self.backend), installed)
            if self.backend in SUPPORTED_BACKENDS:
                error.message = (f"QP backend {self.backend!r} is supported but not installed "
                                 f"(installed QP backends: {', '.join(installed)}); "
                                 f"install it with `pip install qpsolvers[{self.backend}]`")
            elif self.backend in qpsolvers.available_solvers:
                error.message = (f"QP backend {self.backend!r} is installed but wbc does not "
                                 f"know how to set its tolerances (supported and installed: "
                                 f"{', '.join(installed)})")
            raise error
        tolerance = _positive_float(self.tolerance, "tolerance")
        object.__setattr__(self, "tolerance", tolerance)
        if self.max_iter is not None:
            if (isinstance(self.max_iter, bool) or not isinstance(self.max_iter, int)
                    or self.max_iter < 1):
                raise QPError(f"SolverSettings: max_iter must be a positive integer or None, "
                              f"got {self.max_iter!r}")
            if ITERATION_LIMIT_OPTION[self.backend] is None:
                raise QPError(f"SolverSettings: {self.backend} has no iteration limit; "
                              f"leave max_iter at None")
        if not isinstance(self.warm_start, bool):
            raise QPError(f"SolverSettings: warm_start must be True or False, "
                          f"got {self.warm_start!r}")
        if not isinstance(self.options, Mapping):
            raise QPError(f"SolverSettings: options must be a mapping of backend option names "
                          f"to values, got {type(self.options).__name__}")
        object.__setattr__(self, "options", MappingProxyType(dict(self.options)))
        if self.max_primal_residual is not None:
            object.__setattr__(self, "max_primal_residual",
                               _positive_float(self.max_primal_residual, "max_primal_residual"))
        options = TOLERANCE_OPTIONS[self.backend](tolerance)
        if self.max_iter is not None:
            options[ITERATION_LIMIT_OPTION[self.backend]] = self.max_iter
        options.update(self.options)
        object.__setattr__(self, "_backend_options", MappingProxyType(options))

    @property
    def backend_options(self) -> Mapping[str, Any]:
        """Keyword arguments given to ``qpsolvers.solve_problem`` for this backend."""
        return self._backend_options  # type: ignore[attr-defined]

    @property
    def uses_warm_start(self) -> bool:
        """True when an initial guess will be passed to the backend."""
        return self.warm_start and self.backend in WARM_START_BACKENDS

    def primal_threshold(self, scale: float) -> float:
        """Largest accepted primal residual for a problem of magnitude ``scale`` (≥ 1)."""
        if self.max_primal_residual is not None:
            return self.max_primal_residual
        return RESIDUAL_MARGIN * self.tolerance * max(1.0, scale)


def _positive_float(value: object, name: str) -> float:
    try:
        number = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError) as exc:
        raise QPError(f"SolverSettings: {name} must be a positive number, got {value!r}") from exc
    if not math.isfinite(number) or number <= 0.0:
        raise QPError(f"SolverSettings: {name} must be a positive finite number, got {number}")
    return number
