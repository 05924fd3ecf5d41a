"""Which QP backend runs, how precisely, and whether it is warm-started.

The one ``tolerance`` ε is mapped onto each backend's own stopping criteria by the
table of :mod:`wbc.solvers.backends`; it also sets the primal-residual threshold that
decides whether a returned point is accepted (:meth:`SolverSettings.primal_threshold`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import qpsolvers

from wbc.exceptions import QPError, UnknownBackendError
from wbc.solvers.backends import BACKENDS, SUPPORTED_BACKENDS, available_backends

RESIDUAL_MARGIN = 10.0
"""Accepted primal residual, in units of ε × the problem's scale (see SolverSettings)."""


@dataclass(frozen=True)
class SolverSettings:
    """Backend, precision and warm start of the QPs.

    Attributes:
        backend: qpsolvers keyword of the backend ("daqp", "proxqp", "quadprog", ...).
        tolerance: ε, mapped onto the backend's own primal, dual and gap tolerances
            (table of :mod:`wbc.solvers.backends`) [unit of the constraint residuals].
        max_iter: iteration limit of the backend, None for its default.
        warm_start: pass the previous solution as initial guess to the backends
            that use one (``BackendProfile.warm_start``).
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
            if BACKENDS[self.backend].iteration_limit is None:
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
        profile = BACKENDS[self.backend]
        options = profile.tolerance_options(tolerance)
        if self.max_iter is not None:
            options[profile.iteration_limit] = self.max_iter
        options.update(self.options)
        object.__setattr__(self, "_backend_options", MappingProxyType(options))

    @property
    def backend_options(self) -> Mapping[str, Any]:
        """Keyword arguments given to ``qpsolvers.solve_problem`` for this backend."""
        return self._backend_options  # type: ignore[attr-defined]

    @property
    def uses_warm_start(self) -> bool:
        """True when an initial guess will be passed to the backend."""
        return self.warm_start and BACKENDS[self.backend].warm_start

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
