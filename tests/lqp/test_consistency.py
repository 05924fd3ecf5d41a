"""Consistency of the LQP solutions: equation of motion, formalisms, backends (acceptance 2).

The oracle (:func:`exact_solution`) solves the weighted problem at the limit ω0 → 0 by SVD;
it shows that the full and action formalisms state the same problem. The backends are
compared with it. With ω0 = 1e-7 the force distribution among the eight redundant foot
points (and so τ) is fixed only by a cost term 1e-14 times smaller than the task's:
the backends' precision on τ differs widely, as the table below records (measured on
this state); q̈ is determined by the tasks and agrees everywhere.
"""

from __future__ import annotations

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
from wbc.lqp import LQPController
from wbc.tasks import JointTask


#: cvxopt's default KKT solver (chol2, the only one qpsolvers reaches) finds the standing
#: iCub rank-deficient in the full formalism: "Rank(A) < p or Rank([P; A; G]) < n".
CVXOPT_FULL = pytest.mark.xfail(
    strict=True, reason="cvxopt chol2 KKT solver rejects the full-formalism iCub QP (solver layer)")

#: Relative error to the oracle reached by each backend, (q̈, τ), full formalism.
FULL_ACCURACY = {
    "clarabel": (1e-9, 0.5),
    "cvxopt": (1e-4, 1e-2),
    "daqp": (1e-10, 1e-8),
    "osqp": (1e-10, 2e-3),
    "piqp": (1e-9, 0.5),
    "proxqp": (1e-8, 2e-3),
    "quadprog": (1e-9, 1e-8),
}
#: Same for the action formalism, whose Hessian has condition ≈ 1e21 (σ_max(S M⁻¹ J_χᵀ)² / ω0²);
#: None: the backend fails on it (the controller falls back). cvxopt and quadprog add
#: 1e-12·max diag(P) ≈ 4e-5 ≫ ω0² to P, which moves q̈ by ≈ 1e-2.
ACTION_ACCURACY = {
    "clarabel": (1e-8, 0.5),
    "cvxopt": (3e-2, 0.2),
    "daqp": None,
    "osqp": (3e-7, 0.5),
    "piqp": (1e-8, 0.2),
    "proxqp": (1e-8, 0.2),
    "quadprog": (3e-2, 0.2),
}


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


def _params(table):
    out = []
    for backend in BACKENDS:
        marks = [CVXOPT_FULL] if backend == "cvxopt" and table is FULL_ACCURACY else []
        out.append(pytest.param(backend, marks=marks, id=backend))
    return out


@pytest.mark.parametrize("backend", _params(FULL_ACCURACY))
def test_full_formalism_solution_satisfies_the_dynamics_and_matches_the_oracle(icub, state, backend):
    q, v, goal = state
    controller = _controller(icub, goal, "full", backend)
    controller.update(q, v, 0.0)
    solution = controller.solution
    assert solution.success, solution.status
    assert _equation_of_motion_residual(icub, v, solution) < 1e-8
    acceleration, _, torque = _exact(icub, state, "full")
    ddq_tolerance, tau_tolerance = FULL_ACCURACY[backend]
    assert _relative(solution.acceleration, acceleration) < min(ddq_tolerance, 1e-4)
    assert _relative(solution.torque, torque) < tau_tolerance


@pytest.mark.parametrize("backend", _params(ACTION_ACCURACY))
def test_action_formalism_solution_satisfies_the_dynamics(icub, state, backend):
    q, v, goal = state
    controller = _controller(icub, goal, "action", backend)
    with pytest.warns(RuntimeWarning) if ACTION_ACCURACY[backend] is None else _no_warning():
        tau = controller.update(q, v, 0.0)
    solution = controller.solution
    if ACTION_ACCURACY[backend] is None:
        assert not solution.success and solution.fallback == "gravity compensation"
        assert np.all(np.isfinite(tau))
        return
    assert solution.success, solution.status
    assert _equation_of_motion_residual(icub, v, solution) < 1e-8  # q̈ eliminated exactly
    acceleration, _, torque = _exact(icub, state, "action")
    ddq_tolerance, tau_tolerance = ACTION_ACCURACY[backend]
    assert _relative(solution.acceleration, acceleration) < ddq_tolerance
    assert _relative(solution.torque, torque) < tau_tolerance


class _no_warning:
    def __enter__(self):
        import warnings

        self._catcher = warnings.catch_warnings()
        self._catcher.__enter__()
        warnings.simplefilter("error", RuntimeWarning)

    def __exit__(self, *exc):
        self._catcher.__exit__(*exc)
        return False
