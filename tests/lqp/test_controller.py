"""LQPController and its problem: matrices without solving, formalism map, fallback, names."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from tests.lqp.conftest import (
    BACKENDS,
    foot_contacts,
    settings,
    standing_configuration,
    standing_world,
)
from wbc import ConfigError, UnknownNameError
from wbc.lqp import ActionFormalism, Constraint, DecisionVector, EquationOfMotion, LQPController
from wbc.solvers import SolverSettings
from wbc.tasks import ContactForceTask, FrameTask, JointTask, TorqueTask


@pytest.fixture
def moving_icub(icub):
    rng = np.random.default_rng(5)
    q = standing_configuration(icub)
    v = rng.normal(scale=0.2, size=icub.nv)
    icub.update(q, v)
    return icub, q, v


def test_full_problem_holds_the_equation_of_motion_and_contact_rows(moving_icub):
    model, q, v = moving_icub
    controller = LQPController(model, [JointTask("posture")], foot_contacts())
    problem = controller.build_problem(0.0)
    layout = controller.layout
    A, b = problem.constraints.A, problem.constraints.b
    assert A.shape == (model.nv + 24, layout.size)
    np.testing.assert_array_equal(A[:model.nv, layout.acceleration], model.mass_matrix)
    np.testing.assert_array_equal(A[:model.nv, layout.action], -layout.wrench_map())
    np.testing.assert_array_equal(b[:model.nv], -model.nonlinear_effects)
    assert problem.constraints.G.shape == (8 * 8, layout.size)  # the cones
    np.testing.assert_array_equal(problem.constraints.lb[layout.torque], -model.tau_max)
    assert problem.size == layout.size == model.nv + 24 + model.na


def test_action_formalism_maps_every_row_written_over_x(moving_icub, rng):
    """X = T χ + t: each mapped row evaluated at χ equals the row over X at X(χ)."""
    model, q, v = moving_icub
    tasks = [JointTask("posture"), FrameTask("hand", "r_hand_palm", weight=0.5), TorqueTask("neck", ["neck_yaw"])]
    full = LQPController(model, tasks, foot_contacts(), formalism="full")
    action = LQPController(model, tasks, foot_contacts(), formalism="action")
    full_problem = full.build_problem(0.0)
    action_problem = action.build_problem(0.0)
    chi = rng.normal(size=action.layout.n_action)
    x = action_problem.recover(chi)
    np.testing.assert_array_equal(x[action.layout.action], chi)
    # the equation of motion holds identically: it is left out of the action problem
    eom_rows = full_problem.constraints.A[:model.nv]
    eom_rhs = full_problem.constraints.b[:model.nv]
    np.testing.assert_allclose(eom_rows @ x, eom_rhs, atol=1e-9 * np.abs(eom_rhs).max())
    assert action_problem.constraints.n_eq == full_problem.constraints.n_eq - model.nv
    np.testing.assert_allclose(action_problem.constraints.A @ chi - action_problem.constraints.b,
                               full_problem.constraints.A[model.nv:] @ x - full_problem.constraints.b[model.nv:],
                               atol=1e-9)
    cones = full_problem.constraints.n_ineq
    np.testing.assert_allclose(action_problem.constraints.G[:cones] @ chi - action_problem.constraints.h[:cones],
                               full_problem.constraints.G @ x - full_problem.constraints.h, atol=1e-9)
    # q̈ bounds became rows: G_b χ ≤ h_b  ⟺  lower ≤ q̈(χ) ≤ upper
    lower, upper = full_problem.constraints.lb[:model.nv], full_problem.constraints.ub[:model.nv]
    bound_rows = action_problem.constraints.G[cones:] @ chi - action_problem.constraints.h[cones:]
    expected = np.concatenate(((x[:model.nv] - upper)[np.isfinite(upper)],
                               (lower - x[:model.nv])[np.isfinite(lower)]))
    np.testing.assert_allclose(bound_rows, expected, atol=1e-9)
    for mapped, original in zip(action_problem.levels[0], full_problem.levels[0]):
        np.testing.assert_allclose(mapped.A @ chi - mapped.b, original.A @ x - original.b, atol=1e-8)
        assert mapped.weight == original.weight


def test_action_formalism_maps_the_equation_of_motion_to_nothing(moving_icub, rng):
    model, q, v = moving_icub
    layout = DecisionVector(model, foot_contacts())
    formalism = ActionFormalism(layout)
    formalism.prepare(model)
    dynamics = EquationOfMotion()
    dynamics.bind(model, layout)
    A, b = np.zeros((model.nv, layout.size)), np.zeros(model.nv)
    dynamics.write_equalities(model, layout, A, b)
    mapped, rhs = formalism.map_rows(A, b)
    assert np.max(np.abs(mapped)) < 1e-9 * np.max(np.abs(A)) * 1e3
    assert np.max(np.abs(rhs)) < 1e-9


@pytest.mark.parametrize("backend", BACKENDS)
def test_an_infeasible_qp_falls_back_reports_and_never_returns_nan(heavy_arm, backend):
    """|q̈| ≤ 1 rad/s² and |τ| ≤ 1e-3 N·m cannot hold the arm against gravity."""
    arm = heavy_arm
    controller = LQPController(arm, [JointTask("arm", target=np.zeros(3))], torque_limits=1e-3,
                               acceleration_limit=1.0, settings=settings(backend))
    q, v = np.array([0.0, 0.3, 0.2]), np.zeros(3)
    with pytest.warns(RuntimeWarning, match="static equilibrium") as record:
        first = controller.update(q, v, 0.0)
        second = controller.update(q, v, 0.01)
    assert len(record) == 1  # one warning per streak of failures
    assert controller.failure_count == 2 and controller.failure_streak == 2
    assert controller.status.startswith("failed")
    assert controller.solution.fallback == "previous torque" and not controller.solution.success
    arm.update(q, v)
    holding = np.clip(-(arm.selection @ arm.gravity_force), -1e-3, 1e-3)
    np.testing.assert_allclose(first, holding)
    np.testing.assert_allclose(second, first)
    assert np.all(np.isfinite(first))


def test_names_of_tasks_and_contacts_are_checked_and_switchable(icub):
    q = standing_configuration(icub)
    with pytest.raises(UnknownNameError, match="lf7"):
        LQPController(icub, [ContactForceTask("push", "lf7")], foot_contacts())
    with pytest.raises(ConfigError, match="posture"):
        LQPController(icub, [JointTask("posture"), JointTask("posture")])
    with pytest.raises(UnknownNameError, match="l_soel"):
        LQPController(icub, [FrameTask("foot", "l_soel")])
    with pytest.raises(ConfigError, match="strategy"):
        LQPController(icub, strategy="lexicographic")
    with pytest.raises(ConfigError, match="formalism"):
        LQPController(icub, formalism="dual")
    controller = LQPController(icub, [JointTask("posture")], foot_contacts())
    with pytest.raises(UnknownNameError, match="postur"):
        controller.deactivate_task("postur")
    with pytest.raises(UnknownNameError, match="rf5"):
        controller.open_contact("rf5")
    icub.update(q, np.zeros(icub.nv))
    rows = controller.build_problem(0.0).constraints.n_eq
    controller.open_contact("lf1")
    assert controller.build_problem(0.0).constraints.n_eq == rows - 3
    controller.deactivate_task("posture")
    assert controller.build_problem(0.0).levels == [[]]
    controller.set_task_weight("posture", 0.5)
    assert controller.task("posture").weight == 0.5


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_last_solution_is_exposed_with_timings_and_sizes(heavy_arm, backend):
    controller = LQPController(heavy_arm, [JointTask("arm", target=np.array([0.1, 0.2, 0.3]))],
                               settings=settings(backend))
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        tau = controller.update(np.zeros(3), np.zeros(3), 0.0)
    solution = controller.solution
    assert solution.success and solution.fallback is None
    np.testing.assert_array_equal(tau, solution.torque)
    assert solution.acceleration.shape == (3,) and solution.n_variables == 6
    assert solution.solve_time > 0.0 and solution.build_time > 0.0 and solution.step_time > 0.0
    assert solution.qp.backend == backend


def test_commanded_force_feeds_the_force_servo(icub):
    from wbc.tasks import ForcePIServo

    q = standing_configuration(icub)
    task = ContactForceTask("press", "lf1", components=[2], target=[40.0], servo=ForcePIServo(ki=1.0),
                            weight=1e-3)
    controller = LQPController(icub, [JointTask("posture"), task], foot_contacts())
    controller.update(q, np.zeros(icub.nv), 0.0)
    np.testing.assert_allclose(task.measured, controller.solution.force("lf1")[[2]])


class ForcedFailure(Constraint):
    """While ``active``, τ of ``joint`` must be both ≤ −1 and ≥ 1: every QP is infeasible."""

    def __init__(self, joint: str) -> None:
        super().__init__("forced failure")
        self.joint = joint
        self.active = True

    def bind(self, model, layout) -> None:
        self.column = layout.torque.start + model.actuated_index(self.joint)

    def inequality_count(self) -> int:
        return 2 if self.active else 0

    def write_inequalities(self, model, layout, matrix, vector) -> None:
        matrix[0, self.column], vector[0] = 1.0, -1.0
        matrix[1, self.column], vector[1] = -1.0, -1.0


def test_the_first_step_fallback_is_the_static_equilibrium_through_the_contacts(icub):
    """J_cᵀ w + Sᵀ τ = n at q̈ = 0, least norm: the base is held by the feet, not by τ alone."""
    q = standing_configuration(icub)
    v = np.random.default_rng(3).normal(scale=0.1, size=icub.nv)
    controller = LQPController(icub, [JointTask("posture")], foot_contacts())
    controller.open_contact("rf1")
    icub.update(q, v)
    torque = controller.static_torque()
    closed = [name for name in controller.contacts if name != "rf1"]
    jacobians = np.vstack([icub.frame_jacobian(name)[:3] for name in closed])
    # the least-norm solution of the rows: τ and the forces together, residual zero
    system = np.hstack((jacobians.T, icub.selection.T))
    action = np.linalg.pinv(system) @ icub.nonlinear_effects
    np.testing.assert_allclose(torque, action[3 * len(closed):], rtol=0, atol=1e-9)
    forces = action[:3 * len(closed)]
    np.testing.assert_allclose(jacobians.T @ forces + icub.selection.T @ torque,
                               icub.nonlinear_effects, rtol=0, atol=1e-9)
    assert forces.reshape(-1, 3)[:, 2].sum() > 0.9 * icub.total_mass * 9.81  # feet carry it


@pytest.mark.parametrize("backend", BACKENDS)
def test_twenty_failed_steps_keep_the_standing_icub_up_and_the_controller_recovers(fresh_icub,
                                                                                  backend):
    """QPs infeasible for 0.2 s from the first step, then feasible: pelvis within 1 cm."""
    model = fresh_icub
    failure = ForcedFailure("torso_pitch")
    controller = LQPController(model, [JointTask("posture", kp=10.0)], foot_contacts(),
                               constraints=[failure], settings=SolverSettings(backend))
    q0 = standing_configuration(model)
    world, adapter, _ = standing_world(model, controller, q0)
    pelvis = 0.0
    with pytest.warns(RuntimeWarning, match="static equilibrium") as record:
        for step in range(50):
            failure.active = step < 20
            world.step(0.01)
            solution = controller.solution
            assert np.all(np.isfinite(adapter.tau)) and np.all(np.isfinite(world.q))
            if step < 20:
                assert not solution.success and controller.status.startswith("failed")
                expected = "static equilibrium" if step == 0 else "previous torque"
                assert solution.fallback == expected
                assert controller.failure_count == controller.failure_streak == step + 1
            else:
                assert solution.success, solution.status
                assert controller.failure_streak == 0
            pelvis = max(pelvis, float(np.linalg.norm(world.q[:3] - q0[:3])))
    assert len([w for w in record if issubclass(w.category, RuntimeWarning)]) == 1
    assert controller.failure_count == 20
    assert pelvis < 0.01


def test_a_malformed_state_is_rejected_before_anything_is_solved(heavy_arm):
    from wbc import DimensionError, NonFiniteError

    controller = LQPController(heavy_arm, [JointTask("arm", kp=10.0)], settings=SolverSettings("daqp"))
    with pytest.raises(DimensionError, match=r"q must have shape \(3,\)"):
        controller.update(np.zeros(4), np.zeros(3), 0.0)
    with pytest.raises(NonFiniteError, match=r"v has non-finite entries at indices \[1\]"):
        controller.update(np.zeros(3), np.array([0.0, np.nan, 0.0]), 0.0)
    assert controller.step_count == 0
