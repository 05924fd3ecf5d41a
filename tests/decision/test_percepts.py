"""Raw percepts (Table 4.1): the CoM of the robot and of what it carries, distances to the box."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from wbc.model import RobotModel

GRASP = ["l_grasp1", "l_grasp2", "l_grasp3", "r_grasp1", "r_grasp2", "r_grasp3"]
BOX_CONTACTS = ["box_c1", "box_c2", "box_c3", "box_c4"]


def _robot_alone(run) -> RobotModel:
    """The iCub without the scene's objects, at the run's robot configuration."""
    robot = RobotModel.icub()
    robot.update(run.world.q[: robot.nq], run.world.v[: robot.nv])
    return robot


def test_a_box_resting_on_the_table_is_no_load_of_the_robot(box_scene):
    run = box_scene
    robot = _robot_alone(run)
    com, velocity = run.decision.raw.loaded_com()
    np.testing.assert_allclose(com, robot.com(), atol=1e-12)
    np.testing.assert_allclose(velocity, 0.0, atol=1e-12)
    # the model's CoM counts the 2.5 kg box 22 cm ahead of the feet: 1.8 cm ahead of the robot's
    assert robot.com()[0] - run.model.com()[0] == pytest.approx(2.5 * 0.224 / 30.85, abs=2e-3)
    percepts = run.decision.raw.measure()
    assert (percepts["comX"], percepts["comY"]) == pytest.approx(tuple(robot.com()[:2]), abs=1e-12)
    middle = np.mean([run.model.frame_position(f)[:2] for f in run.config.decision.feet], axis=0)
    box = run.model.frame_position("box")[:2]
    assert percepts["dFeetBox"] == pytest.approx(float(np.linalg.norm(box - middle)), abs=1e-12)
    assert percepts["dFeetBox"] == pytest.approx(0.224, abs=2e-3)


def test_a_held_box_counts_by_the_share_of_its_weight_the_table_does_not_bear(box_scene):
    run, raw = box_scene, box_scene.decision.raw
    for name in GRASP:  # held by the hands in the simulator …
        run.scene.closures[name].enable()
    for name in BOX_CONTACTS:  # … while the table bears 40 % of its weight
        run.scene.contacts[name] = SimpleNamespace(normal_force=0.4 * 2.5 * 9.81 / 4)
    robot = _robot_alone(run)
    expected = ((robot.total_mass * robot.com() + 0.6 * 2.5 * run.model.frame_position("box"))
                / (robot.total_mass + 0.6 * 2.5))
    np.testing.assert_allclose(raw.loaded_com()[0], expected, atol=1e-12)
    for name in BOX_CONTACTS:  # lifted off the table: all of it
        run.scene.contacts[name] = SimpleNamespace(normal_force=0.0)
    np.testing.assert_allclose(raw.loaded_com()[0], run.model.com(), atol=1e-12)
    for name in GRASP:  # let go: none of it, whatever the table bears
        run.scene.closures[name].disable()
    np.testing.assert_allclose(raw.loaded_com()[0], robot.com(), atol=1e-12)


def test_a_door_on_its_hinge_is_no_load_of_the_robot(door_scene):
    robot = _robot_alone(door_scene)
    np.testing.assert_allclose(door_scene.decision.raw.loaded_com()[0], robot.com(), atol=1e-12)
