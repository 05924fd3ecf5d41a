"""Obstacle avoidance (Eq. 2.7): linearised distance against finite differences, closed loop."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from tests.conftest import random_configuration
from tests.lqp.conftest import BACKENDS
from tests.serial_arm import serial_arm
from wbc import ConfigError, UnknownNameError
from wbc.lqp import DecisionVector, LQPController, ObstacleAvoidance
from wbc.model.shapes import model_shape_distance
from wbc.sim import Plane, Point, Sphere, TorqueController, World
from wbc.solvers import SolverSettings
from wbc.tasks import FrameTask

WALL = Plane("wall", "universe", normal=(-1.0, 0.0, 0.0), offset=-0.4)  # the plane x = 0.4
HAND = Point("hand", "end_effector")
STEP = 1e-6


def test_distance_jacobian_matches_finite_differences(icub, rng):
    q = random_configuration(icub, rng)
    v = rng.normal(scale=0.5, size=icub.nv)
    icub.update(q, v)
    pair = ObstacleAvoidance("hands", Sphere("left", "l_hand_palm", radius=0.03),
                             Sphere("right", "r_hand_palm", radius=0.04))
    _, jacobian, _ = pair.distance_terms(icub)
    distances = []
    for sign in (1.0, -1.0):
        icub.update(pin.integrate(icub.model, q, sign * STEP * v), v)
        distances.append(model_shape_distance(icub, pair.shape_a, pair.shape_b).distance)
    assert jacobian @ v == pytest.approx((distances[0] - distances[1]) / (2 * STEP), abs=1e-7)


def test_distance_drift_matches_finite_differences_for_a_fixed_plane(heavy_arm, rng):
    arm = heavy_arm
    q, v = np.array([0.3, -0.4, 0.9]), rng.normal(size=3)
    pair = ObstacleAvoidance("wall", HAND, WALL)
    arm.update(q, v)
    _, _, drift = pair.distance_terms(arm)
    rates = []
    for sign in (1.0, -1.0):
        arm.update(pin.integrate(arm.model, q, sign * STEP * v), v)
        rates.append(pair.distance_terms(arm)[1] @ v)
    assert drift == pytest.approx((rates[0] - rates[1]) / (2 * STEP), abs=1e-6)


def test_endpoint_row_is_eq_2_7_with_a_margin(heavy_arm):
    arm = heavy_arm
    arm.update(np.array([0.3, -0.4, 0.9]), np.array([0.5, -0.2, 0.3]))
    pair = ObstacleAvoidance("wall", HAND, WALL, margin=0.01, horizon=0.2, prediction="endpoint")
    layout = DecisionVector(arm)
    pair.bind(arm, layout)
    G, h = np.zeros((1, layout.size)), np.zeros(1)
    pair.write_inequalities(arm, layout, G, h)
    distance, jacobian, drift = pair.distance_terms(arm)
    rate = jacobian @ arm.v
    scale = 0.2**2 / 2
    np.testing.assert_allclose(scale * G[0, :3], -scale * jacobian)
    assert scale * h[0] == pytest.approx(distance - 0.01 + 0.2 * rate + scale * drift)


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_hand_stops_at_the_margin_in_front_of_a_wall(arm, backend):
    """The hand is sent 10 cm behind a wall the simulator does not know about (no gravity)."""
    goal = np.array([0.5, 0.05, -0.2])
    reach = FrameTask("reach", "end_effector", components="position", target=goal, kp=30.0)
    margin = 0.01
    avoidance = ObstacleAvoidance("wall", HAND, WALL, margin=margin)
    controller = LQPController(arm, [reach], constraints=[avoidance], settings=SolverSettings(backend=backend))
    world = World(arm, q=np.array([0.0, 0.5, 1.0]))
    world.add_controller(TorqueController(controller))
    closest = np.inf
    for _ in range(300):
        world.step(0.01)
        arm.update(world.q, world.v)
        closest = min(closest, model_shape_distance(arm, HAND, WALL).distance)
    assert closest >= margin - 1e-3
    assert closest < margin + 2e-3  # it did go to the wall
    assert controller.failure_count == 0


def test_without_avoidance_the_hand_goes_through(arm):
    reach = FrameTask("reach", "end_effector", components="position", target=np.array([0.5, 0.05, -0.2]), kp=30.0)
    world = World(arm, q=np.array([0.0, 0.5, 1.0]))
    world.add_controller(TorqueController(LQPController(arm, [reach])))
    for _ in range(300):
        world.step(0.01)
    arm.update(world.q, world.v)
    assert model_shape_distance(arm, HAND, WALL).distance < -0.05


def test_bad_pairs_fail_early(heavy_arm):
    from wbc.model.shapes import Box

    with pytest.raises(ConfigError):
        ObstacleAvoidance("bad", Box("a", "end_effector"), Box("b", "universe"))
    pair = ObstacleAvoidance("bad", Point("p", "hand_tip"), WALL)
    with pytest.raises(UnknownNameError, match="hand_tip"):
        LQPController(heavy_arm, constraints=[pair])


def test_an_obstacle_of_unobserved_acceleration_leaves_its_dofs_out_of_the_row():
    """A board on a vertical slider under the arm's tip: its q̈ column only with the model's
    acceleration; the distance rate counts its velocity either way (§3.3.2)."""
    from wbc.model import PrismaticBody, RobotModel
    from wbc.model.scene_objects import box_inertia
    from wbc.model.shapes import Box

    board = PrismaticBody("board", pin.SE3(np.eye(3), np.array([0.28, 0.0, -0.45])),
                          box_inertia(1.0, (0.4, 0.4, 0.02)), axis=(0.0, 0.0, 1.0))
    arm = RobotModel(serial_arm(gravity=(0.0, 0.0, -9.81)).model, objects=[board])
    q = np.array([0.0, 0.5, 1.0, 0.0])
    board_dof = arm.v_slice("board_joint").start
    v = np.array([0.1, -0.2, 0.3, 0.0])
    v[board_dof] = 0.05  # the board rises
    arm.update(q, v)
    shape = Box("board", "board", half_extents=(0.2, 0.2, 0.01))
    rows = {}
    for mode in ("model", "zero"):
        pair = ObstacleAvoidance("board", HAND, shape, margin=0.0, obstacle_acceleration=mode)
        layout = DecisionVector(arm)
        pair.bind(arm, layout)
        G, h = np.zeros((1, layout.size)), np.zeros(1)
        pair.write_inequalities(arm, layout, G, h)
        rows[mode] = (G[0, layout.acceleration], h[0])
    _, jacobian, _ = pair.distance_terms(arm)
    assert jacobian[board_dof] == pytest.approx(-1.0)  # the board's rise closes the gap
    assert rows["model"][0][board_dof] == pytest.approx(1.0)
    assert rows["zero"][0][board_dof] == 0.0
    arm_dofs = np.arange(arm.nv) != board_dof
    np.testing.assert_allclose(rows["zero"][0][arm_dofs], rows["model"][0][arm_dofs])
    assert rows["zero"][1] == pytest.approx(rows["model"][1])  # a slider adds no drift
    with pytest.raises(ConfigError, match="obstacle_acceleration"):
        ObstacleAvoidance("board", HAND, shape, obstacle_acceleration="guess")
