"""The reduced formalism: the full formalism's QP over n_action variables, and what it solves."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from tests.lqp.conftest import BACKENDS, foot_contacts, settings, standing_configuration
from wbc.lqp import LQPController, PointContact, ReducedFormalism
from wbc.tasks import FrameTask, JointTask, TorqueTask


@pytest.fixture
def moving_icub(icub):
    rng = np.random.default_rng(8)
    icub.update(standing_configuration(icub), rng.normal(scale=0.2, size=icub.nv))
    return icub


def _problems(model, contacts, tasks=None):
    """(full, reduced) problems of the same controller at the model's state, and its layout."""
    tasks = tasks or [JointTask("posture"), FrameTask("hand", "r_hand_palm", weight=0.5),
                      TorqueTask("neck", ["neck_yaw"])]
    controller = LQPController(model, tasks, contacts, formalism="full")
    reduced = LQPController(model, tasks, contacts, formalism="reduced")
    return controller.build_problem(0.0), reduced.build_problem(0.0), controller.layout


def test_every_z_solves_the_equation_of_motion_and_the_norm_is_kept(moving_icub, rng):
    """X(z) = P z + t₀ meets M q̈ + n = J_χᵀ χ; ‖X(z)‖² − ‖z‖² is the same for every z."""
    model = moving_icub
    full, reduced, layout = _problems(model, foot_contacts())
    eom_rows, eom_rhs = full.constraints.A[:model.nv], full.constraints.b[:model.nv]
    offsets = []
    for _ in range(4):
        z = rng.normal(scale=10.0, size=reduced.size)
        x = reduced.recover(z)
        np.testing.assert_allclose(eom_rows @ x, eom_rhs, rtol=0,
                                   atol=1e-9 * max(1.0, np.abs(eom_rows).max() * np.abs(x).max()))
        offsets.append(x @ x - z @ z)
    np.testing.assert_allclose(offsets, offsets[0], rtol=1e-10, atol=1e-9)
    basis = reduced.formalism.basis
    np.testing.assert_allclose(basis.T @ basis, np.eye(reduced.size), atol=1e-10)


def test_rows_and_bounds_over_z_are_the_full_problem_rows_at_x_of_z(moving_icub, rng):
    """Each row over z at z equals the full problem's row at X(z); an open contact is fixed."""
    model = moving_icub
    contacts = foot_contacts()
    contacts[0].open()
    full, reduced, layout = _problems(model, contacts)
    z = rng.normal(scale=5.0, size=reduced.size)
    x = reduced.recover(z)
    given, stated = full.constraints, reduced.constraints
    n_eq = given.n_eq - model.nv  # the contact rows, without the equation of motion
    np.testing.assert_allclose(stated.A[:n_eq] @ z - stated.b[:n_eq],
                               given.A[model.nv:] @ x - given.b[model.nv:], atol=1e-9)
    # the open contact's force: three equality rows after the contact rows
    np.testing.assert_allclose(stated.A[n_eq:] @ z - stated.b[n_eq:], x[layout.wrench("lf1")],
                               atol=1e-9)
    cones = given.n_ineq
    np.testing.assert_allclose(stated.G[:cones] @ z - stated.h[:cones],
                               given.G @ x - given.h, atol=1e-9)
    free = given.lb != given.ub
    upper, lower = free & np.isfinite(given.ub), free & np.isfinite(given.lb)
    expected = np.concatenate(((x - given.ub)[upper], (given.lb - x)[lower]))
    np.testing.assert_allclose(stated.G[cones:] @ z - stated.h[cones:], expected, atol=1e-9)
    assert stated.lb is None and stated.ub is None
    # the equation of motion left out still sets the scale of the relative tolerances
    assert given.magnitude == 0.0
    assert stated.magnitude == np.abs(model.nonlinear_effects).max() > 1.0
    for mapped, original in zip(reduced.levels[0], full.levels[0]):
        np.testing.assert_allclose(mapped.A @ z - mapped.b, original.A @ x - original.b,
                                   atol=1e-9 * max(1.0, np.abs(original.A @ x).max()))
    assert isinstance(reduced.formalism, ReducedFormalism)


def _pinned(model, goal, backend, eliminate):
    """Stiff posture, μ = 0.1, four-facet cones, torque limits 15 N·m: rows bind."""
    contacts = [PointContact(c.name, c.frame, mu=0.1, npan=4) for c in foot_contacts()]
    return LQPController(model, [JointTask("posture", kp=400.0, target=goal)], contacts,
                         settings=settings(backend), torque_limits=15.0,
                         eliminate_dynamics=eliminate)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("case", ["posture", "pinned", "open contact"])
def test_the_full_formalism_solved_reduced_gives_the_same_step(icub, backend, case):
    """eliminate_dynamics (the default) against the 94-variable QP: same q̈ and τ."""
    rng = np.random.default_rng(3)
    q = standing_configuration(icub)
    v = rng.normal(scale=0.1, size=icub.nv)
    goal = standing_configuration(icub, {"torso_pitch": 0.6, "torso_roll": 0.3, "l_elbow": 1.2,
                                         "r_shoulder_pitch": -1.0, "l_hip_roll": 0.3})[7:]
    solutions = []
    for eliminate in (True, False):
        if case == "pinned":
            controller = _pinned(icub, goal, backend, eliminate)
        else:
            controller = LQPController(icub, [JointTask("posture", kp=10.0, target=goal)],
                                       foot_contacts(), settings=settings(backend),
                                       eliminate_dynamics=eliminate)
            if case == "open contact":
                controller.open_contact("rf2")
        with warnings.catch_warnings():
            warnings.simplefilter("error", RuntimeWarning)
            controller.update(q, v, 0.0)
        solution = controller.solution
        assert solution.success, solution.status
        assert solution.qp.x.shape == (controller.layout.size,)  # over X in both cases
        solutions.append(solution)
    fast, full = solutions
    assert (fast.n_variables, fast.n_equalities, fast.n_inequalities) == (
        full.n_variables, full.n_equalities, full.n_inequalities)
    scale = np.abs(full.torque).max()
    np.testing.assert_allclose(fast.torque, full.torque, rtol=0, atol=1e-6 * scale)
    np.testing.assert_allclose(fast.acceleration, full.acceleration, rtol=0,
                               atol=1e-6 * np.abs(full.acceleration).max())
    if case == "open contact":
        assert np.abs(fast.force("rf2")).max() < 1e-9
