"""Consistency of the LQP solutions: equation of motion, formalisms, backends (acceptance 2).

The oracle (:func:`exact_solution`) solves the weighted problem at the limit ω0 → 0 by SVD;
it shows that the full and action formalisms state the same problem. With ω0 = 1e-7 the
force distribution among the eight redundant foot points (and so τ) is decided by T0
alone: the solver layer states each QP where its cost is diagonal and refines those
directions in a second stage (:mod:`wbc.solvers.two_stage`), so that every backend, in
both formalisms, finds the same q̈ and τ. Criteria at solver tolerance 1e-10 (1e-9 for
osqp): M q̈ + n − g − J_cᵀ w_c − Sᵀτ = 0 to 1e-8; the formalisms agree on τ to 1 % and
on q̈ to 1e-4 (relative); every backend agrees with the others on q̈ to 1e-4 and on τ
to 1 %. Measured on these states, every backend reaches far better (``ACCURACY``).
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
import scipy.linalg

from tests.lqp.conftest import (
    BACKENDS,
    FOOT_POINTS,
    exact_solution,
    foot_contacts,
    settings,
    standing_configuration,
    strictly_feasible,
)
from wbc.lqp import LQPController, PointContact
from wbc.tasks import JointTask

FORMALISMS = ("full", "action")
#: Relative error to the oracle, (q̈, τ), both formalisms, of every backend.
#: Measured: q̈ ≤ 9e-11 and τ ≤ 6e-11 (the oracle itself: 1e-10 between formalisms).
ACCURACY = {backend: (1e-9, 1e-9) for backend in BACKENDS}
#: The criteria of the module docstring (relative).
FORMALISM_AGREEMENT = {"acceleration": 1e-4, "torque": 1e-2}
BACKEND_AGREEMENT = {"acceleration": 1e-4, "torque": 1e-2}


@pytest.fixture(scope="module")
def state(icub):
    """Standing iCub moving without moving its feet, asked for another posture."""
    rng = np.random.default_rng(11)
    q = standing_configuration(icub)
    icub.update(q, np.zeros(icub.nv))
    contact_jacobian = np.vstack([icub.frame_jacobian(n)[:3] for n in FOOT_POINTS])
    feet_still = scipy.linalg.null_space(contact_jacobian)
    v = feet_still @ rng.normal(scale=0.3, size=feet_still.shape[1])
    goal = standing_configuration(icub, {"torso_pitch": 0.15, "l_elbow": 0.7, "r_shoulder_pitch": -0.2})
    return q, v, goal[7:]


def _controller(model, goal, formalism, backend):
    return LQPController(model, [JointTask("posture", kp=10.0, target=goal)], foot_contacts(),
                         formalism=formalism, settings=settings(backend))


def _pinned_controller(model, goal, formalism, backend):
    """Stiff posture, μ = 0.1 and four-facet cones: cone facets bind along the force split."""
    contacts = [PointContact(name, name, mu=0.1, npan=4) for name in FOOT_POINTS]
    return LQPController(model, [JointTask("posture", kp=400.0, target=goal)], contacts,
                         formalism=formalism, settings=settings(backend), torque_limits=15.0)


@pytest.fixture(scope="module")
def solutions(icub, state):
    """Lazily solved steps: solutions[(case, backend, formalism)] -> ControlSolution."""
    q, v, goal = state
    pinned_goal = standing_configuration(icub, {
        "torso_pitch": 0.6, "torso_roll": 0.3, "l_elbow": 1.2, "r_shoulder_pitch": -1.0,
        "l_hip_roll": 0.3})[7:]
    cache = {}

    def solve(case, backend, formalism):
        key = (case, backend, formalism)
        if key not in cache:
            if case == "posture":
                controller = _controller(icub, goal, formalism, backend)
            else:
                controller = _pinned_controller(icub, pinned_goal, formalism, backend)
            controller.update(q, v, 0.0)
            cache[key] = controller.solution
        return cache[key]

    return solve


def _exact(model, state, formalism):
    q, v, goal = state
    controller = _controller(model, goal, formalism, "daqp")
    model.update(q, v)
    problem = controller.build_problem(0.0)
    x = exact_solution(problem)
    assert strictly_feasible(problem, x)  # the oracle ignores inequalities: none may be active
    return controller.layout.split(problem.recover(x))


def _relative(a, b):
    return float(np.linalg.norm(a - b) / np.linalg.norm(b))


def _equation_of_motion_residual(model, v, solution) -> float:
    """M q̈ + N q̇ − g − Σ J_cᵀ w_c − Sᵀ τ (thesis Eq. 2.1 with n = N q̇) [N, N·m], ∞-norm."""
    wrench_force = sum(model.frame_jacobian(name)[:3].T @ w for name, w in solution.wrenches.items())
    residual = (model.mass_matrix @ solution.acceleration + model.coriolis_matrix @ v
                - model.gravity_force - wrench_force - model.selection.T @ solution.torque)
    return float(np.max(np.abs(residual)))


def test_the_two_formalisms_state_the_same_problem(icub, state):
    full_acceleration, _, full_torque = _exact(icub, state, "full")
    action_acceleration, _, action_torque = _exact(icub, state, "action")
    assert _relative(action_acceleration, full_acceleration) < 1e-8
    assert _relative(action_torque, full_torque) < 1e-8


@pytest.mark.parametrize("formalism", FORMALISMS)
@pytest.mark.parametrize("backend", BACKENDS)
def test_the_solution_satisfies_the_dynamics_and_matches_the_oracle(icub, state, solutions,
                                                                     backend, formalism):
    solution = solutions("posture", backend, formalism)
    assert solution.success, solution.status
    icub.update(state[0], state[1])
    assert _equation_of_motion_residual(icub, state[1], solution) < 1e-8
    acceleration, _, torque = _exact(icub, state, formalism)
    acceleration_accuracy, torque_accuracy = ACCURACY[backend]
    assert _relative(solution.acceleration, acceleration) < acceleration_accuracy
    assert _relative(solution.torque, torque) < torque_accuracy


@pytest.mark.parametrize("case", ["posture", "pinned force split"])
@pytest.mark.parametrize("backend", BACKENDS)
def test_the_two_formalisms_give_the_same_torques(icub, state, solutions, backend, case):
    full, action = (solutions(case, backend, formalism) for formalism in FORMALISMS)
    assert full.success and action.success, (full.status, action.status)
    icub.update(state[0], state[1])
    for solution in (full, action):
        assert _equation_of_motion_residual(icub, state[1], solution) < 1e-8
    assert _relative(action.acceleration, full.acceleration) < FORMALISM_AGREEMENT["acceleration"]
    assert _relative(action.torque, full.torque) < FORMALISM_AGREEMENT["torque"]


@pytest.mark.parametrize("case", ["posture", "pinned force split"])
@pytest.mark.parametrize("formalism", FORMALISMS)
def test_every_backend_agrees_with_the_others(solutions, formalism, case):
    by_backend = {backend: solutions(case, backend, formalism) for backend in BACKENDS}
    assert all(s.success for s in by_backend.values()), {b: s.status for b, s in by_backend.items()}
    for a, b in itertools.combinations(BACKENDS, 2):
        first, second = by_backend[a], by_backend[b]
        acceleration = _relative(first.acceleration, second.acceleration)
        assert acceleration < BACKEND_AGREEMENT["acceleration"], (a, b)
        assert _relative(first.torque, second.torque) < BACKEND_AGREEMENT["torque"], (a, b)


def test_the_pinned_case_binds_cone_facets_along_the_force_split(solutions):
    """The second case is what it claims: facets of the friction cones active at the optimum."""
    from wbc.lqp import friction_cone_facets

    solution = solutions("pinned force split", "daqp", "full")
    facets = friction_cone_facets(0.1, np.array([0.0, 0.0, 1.0]), 4)
    forces = np.array([solution.wrenches[name] for name in FOOT_POINTS])
    slack = -(forces @ facets.T)  # ≥ 0 inside each cone [N]
    assert slack.min() > -1e-8
    assert int(np.sum(slack < 1e-8)) >= 2
