"""Task goals of a config resolved against the initial state (wbc.scenarios.control)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from tests.scenarios.conftest import standing_document
from wbc.config import CoMTarget, FrameTarget, parse_config
from wbc.scenarios import build_model, initial_configuration
from wbc.scenarios.control import build_task, com_goal, frame_goal, set_task_goal


@pytest.fixture(scope="module")
def standing():
    config = parse_config(standing_document(), "standing.yaml")
    model = build_model(config)
    q0 = initial_configuration(config, model)
    posture = {j: float(q0[model.q_slice(j)][0]) for j in model.actuated_joint_names}
    return config, model, posture


def test_the_initial_state_puts_the_soles_on_the_floor(standing):
    _, model, _ = standing
    for sole in ("l_sole", "r_sole"):
        assert abs(model.frame_position(sole)[2]) < 2e-6
    assert model.frame_position("l_sole")[1] < 0.0  # the left foot at −y: the iCub faces −x


def test_frame_goals_absolute_relative_and_from_another_frame():
    current = pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, 0.3), np.array([0.1, 0.2, 0.3]))
    handle = pin.SE3(pin.rpy.rpyToMatrix(0.2, 0.0, 0.0), np.array([-0.2, 0.0, 0.5]))
    absolute = frame_goal(FrameTarget(position=[1.0, 2.0, 3.0]), current)
    np.testing.assert_allclose(absolute.translation, [1, 2, 3])
    np.testing.assert_allclose(absolute.rotation, current.rotation)  # orientation kept
    relative = frame_goal(FrameTarget(position=[0.0, 0.0, 0.1], relative=True), current)
    np.testing.assert_allclose(relative.translation, [0.1, 0.2, 0.4])
    turned = frame_goal(FrameTarget(rpy=[0.0, 0.0, 0.1], relative=True), current)
    np.testing.assert_allclose(pin.rpy.matrixToRpy(turned.rotation), [0, 0, 0.4], atol=1e-12)
    reach = frame_goal(FrameTarget(frame="handle", position=[0.0, 0.0, -0.01]), current, handle)
    np.testing.assert_allclose(reach.translation, [-0.2, 0.0, 0.49])
    np.testing.assert_allclose(reach.rotation, handle.rotation)


def test_com_goal_above_the_feet_keeps_or_sets_the_height(standing):
    _, model, _ = standing
    feet = ["lf1", "lf2", "lf3", "lf4", "rf1", "rf2", "rf3", "rf4"]
    centre = np.mean([model.frame_position(f)[:2] for f in feet], axis=0)
    above = com_goal(CoMTarget(above=feet), model)
    np.testing.assert_allclose(above[:2], centre)
    assert above[2] == pytest.approx(model.com()[2])
    lowered = com_goal(CoMTarget(above=feet, position=[0.0, 0.0, 0.4]), model)
    assert lowered[2] == 0.4


def test_joint_task_target_merges_the_initial_posture(standing):
    config, model, posture = standing
    task_config = parse_config(standing_document(tasks=[
        {"name": "arm", "type": "joint", "joints": ["l_elbow", "l_shoulder_roll"],
         "target": {"l_elbow": 1.0}}]), "x").tasks[0]
    task = build_task(task_config, model, posture, 0.01)
    goal = task.goal(model, 0.0).position
    np.testing.assert_allclose(goal, [1.0, posture["l_shoulder_roll"]])


def test_frame_goal_with_a_duration_follows_a_minimum_jerk_path(standing):
    config, model, posture = standing
    task_config = parse_config(standing_document(tasks=[
        {"name": "hand", "type": "frame", "frame": "l_hand_palm", "components": "position"}]),
        "x").tasks[0]
    task = build_task(task_config, model, posture, 0.01)
    start = model.frame_position("l_hand_palm")
    set_task_goal(task, {"position": [0.0, 0.0, 0.1], "relative": True, "duration": 1.0},
                  model, 2.0, posture)
    np.testing.assert_allclose(task.goal(model, 2.0).position.translation, start, atol=1e-12)
    np.testing.assert_allclose(task.goal(model, 2.5).position.translation, start + [0, 0, 0.05],
                               atol=1e-12)
    np.testing.assert_allclose(task.goal(model, 3.5).position.translation, start + [0, 0, 0.1],
                               atol=1e-12)


@pytest.mark.parametrize("avoid_obstacles", [True, False])
def test_avoidance_pairs_are_constraints_unless_switched_off(avoid_obstacles):
    from wbc.lqp import ObstacleAvoidance
    from wbc.model.shapes import Point, Sphere
    from wbc.scenarios.control import avoided_pairs, build_controller
    from wbc.scenarios.scene import build_world

    ball = {"name": "ball", "geometry": {"kind": "sphere", "radius": 0.05},
            "pose": {"position": [-0.2, -0.1, 0.5]}}
    document = standing_document(environment={"objects": [ball]})
    document["controller"] = {**document["controller"], "avoid_obstacles": avoid_obstacles,
                              "avoidance": [
        {"name": "hand", "frame": "l_hand_palm", "radius": 0.03, "obstacle": "ball"},
        {"name": "wrist", "frame": "l_hand", "obstacle": "ball", "obstacle_acceleration": "zero"}]}
    config = parse_config(document, "avoid.yaml")
    model = build_model(config)
    scene = build_world(config, model, initial_configuration(config, model))
    pairs = avoided_pairs(config, scene.shapes)
    assert isinstance(pairs["hand"][0], Sphere) and pairs["hand"][0].radius == 0.03
    assert type(pairs["wrist"][0]) is Point  # radius 0: the frame's origin
    assert pairs["hand"][1] is scene.shapes["ball"]
    controller = build_controller(config, model, scene.shapes, None)
    avoidances = {c.name: c for c in controller.builder.constraints
                  if isinstance(c, ObstacleAvoidance)}
    if avoid_obstacles:
        assert sorted(avoidances) == ["hand", "wrist"]
        assert avoidances["hand"].obstacle_acceleration == "model"
        assert avoidances["wrist"].obstacle_acceleration == "zero"
        assert avoidances["hand"].margin == 0.002
    else:
        assert avoidances == {}
