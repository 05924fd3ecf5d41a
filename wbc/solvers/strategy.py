"""What the weighted and hierarchical strategies share: levels, warm start, data checks."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from wbc.exceptions import DimensionError, QPError
from wbc.solvers.build import DEFAULT_REGULARIZATION, check_regularization
from wbc.solvers.constraints import Constraints
from wbc.solvers.equalities import DEFAULT_RANK_TOLERANCE, IndependentEqualities
from wbc.solvers.objective import Objective
from wbc.solvers.settings import SolverSettings
from wbc.solvers.solution import Solution

Levels = Sequence[Sequence[Objective]]
"""Objectives grouped by priority, level 0 (the most important) first."""


def check_levels(levels: Levels, constraints: Constraints | None
                 ) -> tuple[list[list[Objective]], int]:
    """Levels as lists, and the number n of variables; raise on mixed sizes or types."""
    if isinstance(levels, Objective):
        raise QPError("levels must be a sequence of levels, each a sequence of Objectives "
                      "(got a single Objective: wrap it as [[objective]])")
    checked = []
    for index, level in enumerate(levels):
        if isinstance(level, Objective):
            raise QPError(f"level {index} must be a sequence of Objectives, got one Objective "
                          f"(wrap it in a list)")
        level = list(level)
        for objective in level:
            if not isinstance(objective, Objective):
                raise QPError(f"level {index} holds a {type(objective).__name__}, "
                              f"expected Objective")
        checked.append(level)
    if constraints is not None and not isinstance(constraints, Constraints):
        raise QPError(f"constraints must be a Constraints block or None, "
                      f"got {type(constraints).__name__}")
    sizes = {objective.n for level in checked for objective in level}
    if constraints is not None:
        n = constraints.n
    elif sizes:
        n = min(sizes)
    else:
        raise QPError("no objective and no Constraints block: the number of variables is unknown")
    for index, level in enumerate(checked):
        for objective in level:
            if objective.n != n:
                raise DimensionError(f"level {index}, {objective.label}: A has {objective.n} "
                                     f"columns, expected n = {n}")
    return checked, n


def level_costs(levels: list[list[Objective]], x: np.ndarray) -> tuple[float, ...]:
    """Σ ω² ‖A x − b‖² of each level at x."""
    return tuple(sum((objective.cost(x) for objective in level), 0.0) for level in levels)


def inconsistent_equalities(reduced: IndependentEqualities, constraints: Constraints,
                            settings: SolverSettings) -> Solution | None:
    """The failure to report if the removed equality rows contradict the kept ones."""
    scale = max(1.0, float(np.abs(constraints.b).max())) if constraints.n_eq else 1.0
    threshold = settings.primal_threshold(scale)
    if reduced.inconsistency <= threshold:
        return None
    status = (f"infeasible: equality row {reduced.worst_row} of {constraints.label} depends on "
              f"the others but its target differs by {reduced.inconsistency:.3g} "
              f"(> {threshold:.3g}) from the same combination of theirs")
    return Solution(x=None, success=False, status=status, primal_residual=np.inf,
                    dual_residual=None, objective=None, solve_time=0.0,
                    backend=settings.backend, iterations=None, failed_level=0)


class Strategy:
    """Base of the strategies: regularisation ω0, rank tolerance and warm-start memory.

    Args:
        regularization: ω0 of the regularisation task T0 = ‖x‖² (cost ω0² ‖x‖², Eq. 2.46).
        rank_tolerance: sine below which an equality row counts as dependent on
            the others and is dropped (see :mod:`wbc.solvers.equalities`).
    """

    def __init__(self, regularization: float = DEFAULT_REGULARIZATION,
                 rank_tolerance: float = DEFAULT_RANK_TOLERANCE) -> None:
        self.regularization = check_regularization(regularization)
        try:
            tolerance = float(rank_tolerance)
        except (TypeError, ValueError) as exc:
            raise QPError(f"rank_tolerance must be a number, got {rank_tolerance!r}") from exc
        if not 0.0 < tolerance < 1.0:
            raise QPError(f"rank_tolerance must be in (0, 1), got {rank_tolerance!r}")
        self.rank_tolerance = tolerance
        self._previous: dict[int, np.ndarray] = {}

    def reset(self) -> None:
        """Forget the previous solutions (no warm start at the next solve)."""
        self._previous.clear()

    def _initial_guess(self, level: int, n: int, settings: SolverSettings) -> np.ndarray | None:
        if not settings.uses_warm_start:
            return None
        guess = self._previous.get(level)
        return guess if guess is not None and guess.shape == (n,) else None

    def _remember(self, level: int, x: np.ndarray) -> None:
        self._previous[level] = x
