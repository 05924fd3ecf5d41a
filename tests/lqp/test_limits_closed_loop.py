"""Limits hold in closed loop (acceptance 4): position, velocity, torque, friction cone.

The simulator has no joint-limit constraint: only the controller keeps the joints
inside. Tasks deliberately ask for too much: a joint target past its stop, a stiff
servo that wants more than the velocity bound, a joint that needs more torque than
its limit allows.
"""

from __future__ import annotations

import numpy as np
import pytest

from tests.lqp.conftest import BACKENDS, FOOT_POINTS, MU, foot_contacts, standing_configuration, standing_world
from wbc.lqp import LQPController, friction_cone_facets
from wbc.sim import TorqueController, WeightController, World
from wbc.solvers import SolverSettings
from wbc.tasks import JointTask



def _joint_positions(model, q):
    return q[[model.q_slice(j).start for j in model.actuated_joint_names]]


def _velocity_limit(model, v_max=5.0):
    return np.minimum(v_max, model.v_max[model.actuated_dofs])


@pytest.mark.parametrize("backend", BACKENDS)
def test_arm_respects_position_velocity_and_torque_limits(heavy_arm, backend):
    arm = heavy_arm
    tasks = [
        JointTask("elbow", ["elbow"], target=[2.6], kp=50.0),  # q_max = 2.0
        JointTask("yaw", ["shoulder_yaw"], target=[-2.4], kp=400.0),  # wants > 4 rad/s
        JointTask("pitch", ["shoulder_pitch"], target=[-0.6], kp=400.0),  # wants > 8 N·m
    ]
    controller = LQPController(arm, tasks, torque_limits={"shoulder_pitch": 8.0},
                               settings=SolverSettings(backend=backend))
    world = World(arm, q=np.array([2.0, 0.4, 0.5]))
    world.add_controller(WeightController())
    adapter = world.add_controller(TorqueController(controller))
    tau_max = np.array([20.0, 8.0, 15.0])
    v_max = _velocity_limit(arm)
    worst = dict(position=-np.inf, velocity=0.0, torque=0.0)
    saturated = dict(velocity=False, torque=False)
    for _ in range(300):
        world.step(0.01)
        q = world.q
        worst["position"] = max(worst["position"], float(np.max(q - arm.q_max)), float(np.max(arm.q_min - q)))
        worst["velocity"] = max(worst["velocity"], float(np.max(np.abs(world.v) / v_max)))
        worst["torque"] = max(worst["torque"], float(np.max(np.abs(adapter.tau) / tau_max)))
        saturated["velocity"] |= bool(np.abs(world.v[0]) > 0.97 * v_max[0])
        saturated["torque"] |= bool(np.abs(adapter.tau[1]) > 0.97 * tau_max[1])
    assert worst["position"] <= 1e-3
    assert world.q[2] > 2.0 - 0.05  # the elbow went to its stop and stays there
    assert worst["velocity"] <= 1.01
    assert worst["torque"] <= 1.0
    assert saturated["velocity"] and saturated["torque"]  # the limits were really reached
    assert controller.failure_count == 0


@pytest.mark.parametrize("backend", BACKENDS)
def test_standing_icub_respects_limits_and_friction_cones(fresh_icub, backend):
    model = fresh_icub
    q0 = standing_configuration(model)
    goal = standing_configuration(model, {"r_elbow": 2.4, "l_shoulder_yaw": 1.7})[7:]  # r_elbow max 1.85
    posture = JointTask("posture", kp=10.0, target=q0[7:])
    reach = JointTask("reach", ["r_elbow", "l_shoulder_yaw"], kp=200.0,
                      target=goal[[model.q_slice(j).start - 7 for j in ("r_elbow", "l_shoulder_yaw")]])
    controller = LQPController(model, [posture, reach], foot_contacts(),
                               settings=SolverSettings(backend=backend))
    world, adapter, contacts = standing_world(model, controller, q0)
    facets = friction_cone_facets(MU, np.array([0.0, 0.0, 1.0]))
    v_max = _velocity_limit(model)
    worst = dict(position=-np.inf, velocity=0.0, torque=0.0, cone=-np.inf, true_cone=-np.inf)
    for _ in range(100):
        world.step(0.01)
        joints = _joint_positions(model, world.q)
        worst["position"] = max(worst["position"], float(np.max(joints - model.q_max[7:])),
                                float(np.max(model.q_min[7:] - joints)))
        worst["velocity"] = max(worst["velocity"], float(np.max(np.abs(world.v[6:]) / v_max)))
        worst["torque"] = max(worst["torque"], float(np.max(np.abs(adapter.tau) / model.tau_max)))
        solution = controller.solution
        if solution.success:
            forces = np.array([solution.force(name) for name in FOOT_POINTS])
            worst["cone"] = max(worst["cone"], float(np.max(forces @ facets.T)))
        for contact in contacts:
            f = contact.force
            worst["true_cone"] = max(worst["true_cone"], float(np.linalg.norm(f[:2]) - MU * f[2]))
    elbow = world.q[model.q_slice("r_elbow").start]
    assert elbow > 1.85 - 0.05  # pushed against its stop
    assert worst["position"] <= 1e-3
    assert worst["velocity"] <= 1.01
    assert worst["torque"] <= 1.0
    assert worst["cone"] <= 1e-6 * model.total_mass * 9.81  # the linearised cone, in the controller
    assert worst["true_cone"] <= 1e-6  # and the simulated contact forces stay in Coulomb's cone
    assert abs(world.q[2] - q0[2]) < 0.02  # still standing


@pytest.mark.parametrize("backend", BACKENDS)
def test_torque_rate_limit_smooths_a_step_of_the_goal(arm, backend):
    """Eq. 2.49: |τ − τ_p| ≤ τ̇_max dt, where the unconstrained step jumps.

    The first step has no previous torque: the limit applies from the second one.
    """
    rate_limit, dt = 50.0, 0.01
    jumps = {}
    for limited in (True, False):
        task = JointTask("arm", target=np.zeros(3), kp=100.0)
        controller = LQPController(arm, [task], torque_rate_limit=rate_limit if limited else None,
                                   settings=SolverSettings(backend=backend))
        world = World(arm, q=np.zeros(3))
        adapter = world.add_controller(TorqueController(controller))
        world.step(dt)
        previous, largest = adapter.tau.copy(), 0.0
        for step in range(100):
            if step == 20:
                task.set_target(np.array([1.0, -0.5, 1.0]))  # a step of the goal
            world.step(dt)
            largest = max(largest, float(np.max(np.abs(adapter.tau - previous))))
            previous = adapter.tau.copy()
        # cvxopt stops at status "unknown" on one step; the fallback (previous τ) is rate-safe
        assert controller.failure_count <= (1 if backend == "cvxopt" else 0)
        jumps[limited] = largest
    assert jumps[True] <= rate_limit * dt * (1 + 1e-6)
    assert jumps[False] > 2 * rate_limit * dt
