"""Solver-agnostic QP layer: objectives and constraints, backends through qpsolvers,
weighted (Algorithm 6) and hierarchical (Algorithm 5) strategies over a stack of levels.

The strategies state each QP where its cost is diagonal and solve it in two stages
(:mod:`wbc.solvers.least_squares`, :mod:`wbc.solvers.two_stage`), so that every
backend resolves the directions only the regularisation decides.

This package knows nothing of robots: a level is a list of :class:`Objective`
(ω² ‖A x − b‖²) and the constraints are one :class:`Constraints` block.
"""

from wbc.exceptions import QPError, UnknownBackendError
from wbc.solvers.backends import (
    BACKENDS,
    FINEST_TOLERANCE,
    SUPPORTED_BACKENDS,
    TOLERANCE_OPTIONS,
    WARM_START_BACKENDS,
    BackendProfile,
    available_backends,
)
from wbc.solvers.build import DEFAULT_REGULARIZATION, build_qp
from wbc.solvers.constraints import Constraints
from wbc.solvers.equalities import (
    DEFAULT_RANK_TOLERANCE,
    EqualityManifold,
    IndependentEqualities,
    RowSpace,
    equality_manifold,
    independent_equalities,
)
from wbc.solvers.hierarchical import HierarchicalStrategy
from wbc.solvers.least_squares import (
    LeastSquaresQP,
    TaskCoordinates,
    state_least_squares,
    task_coordinates,
)
from wbc.solvers.objective import Objective
from wbc.solvers import observers
from wbc.solvers.observers import observe_qps
from wbc.solvers.settings import SolverSettings
from wbc.solvers.solution import LevelStatistics, Solution
from wbc.solvers.solve import solve_qp
from wbc.solvers.two_stage import solve_least_squares
from wbc.solvers.weighted import WeightedStrategy

__all__ = [
    "BACKENDS",
    "BackendProfile",
    "FINEST_TOLERANCE",
    "Constraints",
    "DEFAULT_RANK_TOLERANCE",
    "DEFAULT_REGULARIZATION",
    "EqualityManifold",
    "HierarchicalStrategy",
    "IndependentEqualities",
    "LeastSquaresQP",
    "LevelStatistics",
    "Objective",
    "QPError",
    "RowSpace",
    "SUPPORTED_BACKENDS",
    "Solution",
    "SolverSettings",
    "TOLERANCE_OPTIONS",
    "TaskCoordinates",
    "UnknownBackendError",
    "WARM_START_BACKENDS",
    "WeightedStrategy",
    "available_backends",
    "build_qp",
    "equality_manifold",
    "independent_equalities",
    "observe_qps",
    "solve_least_squares",
    "solve_qp",
    "state_least_squares",
    "task_coordinates",
]
