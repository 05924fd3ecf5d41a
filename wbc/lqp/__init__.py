"""The LQP whole-body controller: constraints over X = [q̈, w_c, τ], formalisms,
problem assembly and :class:`LQPController` (chapter 2).
"""

from wbc.lqp.anticipation import upper_acceleration_bound
from wbc.lqp.avoidance import ObstacleAvoidance
from wbc.lqp.behaviour import Behaviour, BehaviourController
from wbc.lqp.closures import BilateralClosure
from wbc.lqp.constraint import Constraint, Interaction
from wbc.lqp.contacts import PointContact, friction_cone_facets, friction_cone_generators
from wbc.lqp.controller import LQPController, default_settings
from wbc.lqp.decision_vector import DecisionVector
from wbc.lqp.dynamics import EquationOfMotion
from wbc.lqp.formalism import (
    ActionFormalism,
    Formalism,
    FullFormalism,
    ReducedFormalism,
    make_formalism,
)
from wbc.lqp.limits import JointLimits, TorqueLimits, TorqueRateLimit
from wbc.lqp.problem import LQPProblem, ProblemBuilder
from wbc.lqp.solution import ControlSolution
from wbc.lqp.zmp import planned_support_polygon, planned_zmp

__all__ = [
    "ActionFormalism",
    "Behaviour",
    "BehaviourController",
    "BilateralClosure",
    "Constraint",
    "ControlSolution",
    "DecisionVector",
    "EquationOfMotion",
    "Formalism",
    "FullFormalism",
    "Interaction",
    "JointLimits",
    "LQPController",
    "LQPProblem",
    "ObstacleAvoidance",
    "PointContact",
    "ProblemBuilder",
    "ReducedFormalism",
    "TorqueLimits",
    "TorqueRateLimit",
    "default_settings",
    "friction_cone_facets",
    "friction_cone_generators",
    "make_formalism",
    "planned_support_polygon",
    "planned_zmp",
    "upper_acceleration_bound",
]
