"""Task servoing on a 3R arm without gravity (acceptance 5): dt = 0.01, 4 s, Kp = 20.

Every formalism × K_H × K_N runs on the fast backend; every other backend runs the
plain combination (full, I, I), checking the same criteria.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from tests.lqp.conftest import BACKENDS
from tests.serial_arm import JOINTS
from wbc.lqp import LQPController
from wbc.sim import TorqueController, World
from wbc.solvers import SolverSettings
from wbc.tasks import FrameTask, JointTask

CI_BACKEND = "daqp"
START = np.array([0.5, -0.3, 0.8])
HAND_GOAL = np.array([0.35, 0.1, 0.05])  # [m], reachable
COMBINATIONS = list(itertools.product(("full", "action"), ("identity", "inertia"),
                                      ("identity", "inverse_inertia")))
CASES = [(CI_BACKEND, *combination) for combination in COMBINATIONS] + [
    (backend, "full", "identity", "identity") for backend in BACKENDS if backend != CI_BACKEND]


def _run(model, tasks, backend, formalism):
    controller = LQPController(model, tasks, formalism=formalism, settings=SolverSettings(backend=backend))
    world = World(model, q=START)
    world.add_controller(TorqueController(controller))
    for _ in range(400):
        world.step(0.01)
    assert controller.failure_count == 0
    return world


@pytest.mark.parametrize("backend, formalism, homogenization, normalization", CASES)
def test_three_joint_tasks_reach_their_goals(arm, backend, formalism, homogenization, normalization):
    tasks = [JointTask(f"joint_{name}", [name], target=[0.1], kp=20.0, homogenization=homogenization,
                       normalization=normalization) for name in JOINTS]
    world = _run(arm, tasks, backend, formalism)
    assert np.sum(np.abs(world.q - 0.1)) <= 1e-3


@pytest.mark.parametrize("backend, formalism, homogenization, normalization", CASES)
def test_end_effector_position_task_reaches_its_goal(arm, backend, formalism, homogenization, normalization):
    task = FrameTask("hand", "end_effector", components="position", target=HAND_GOAL, kp=20.0,
                     homogenization=homogenization, normalization=normalization)
    world = _run(arm, [task], backend, formalism)
    arm.update(world.q, world.v)
    assert np.linalg.norm(arm.frame_position("end_effector") - HAND_GOAL) <= 1e-3


@pytest.mark.parametrize("backend", BACKENDS)
def test_feed_forward_tracks_a_trajectory_closely(arm, backend):
    """A minimum-jerk reach in 1.5 s: with ẗ_goal and ṫ_goal in Eq. 2.41 the hand stays on it."""
    from wbc.tasks import MinimumJerkTrajectory

    arm.update(START, np.zeros(3))
    start = arm.frame_position("end_effector")
    trajectory = MinimumJerkTrajectory(start, HAND_GOAL, duration=1.5)
    errors = {}
    for label, feed_forward in (("tracking", True), ("reaching", False)):
        task = FrameTask("hand", "end_effector", components="position", kp=20.0)
        if feed_forward:
            task.set_trajectory(trajectory)
        else:  # the same moving goal, without its velocity and acceleration
            from wbc.tasks import TrajectoryPoint

            task.set_trajectory(lambda t: TrajectoryPoint(trajectory(t).position, np.zeros(3), np.zeros(3)))
        controller = LQPController(arm, [task], settings=SolverSettings(backend=backend))
        world = World(arm, q=START)
        world.add_controller(TorqueController(controller))
        worst = 0.0
        for _ in range(200):
            world.step(0.01)
            arm.update(world.q, world.v)
            worst = max(worst, float(np.linalg.norm(arm.frame_position("end_effector")
                                                    - trajectory(world.t).position)))
        errors[label] = worst
    assert errors["tracking"] < 2e-3
    assert errors["reaching"] > 5 * errors["tracking"]
