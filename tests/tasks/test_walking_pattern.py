"""Walking pattern generator: footsteps, support schedule and ZMP reference (§3.1.2)."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from scipy.spatial import ConvexHull

from wbc.exceptions import ConfigError, DimensionError
from wbc.tasks.walking_pattern import StepParameters, WalkingPattern, yaw_of
from wbc.tasks.zmp_preview import ZMPReference

#: The iCub's standing soles: facing −x (yaw π), left foot at −y.
HEADING = math.pi
LEFT = pin.SE3(pin.utils.rpyToMatrix(0.0, 0.0, HEADING), np.array([0.018, -0.068, 0.0]))
RIGHT = pin.SE3(pin.utils.rpyToMatrix(0.0, 0.0, HEADING), np.array([0.018, 0.068, 0.0]))
START = np.array([0.018, 0.0])
FORWARD = np.array([-1.0, 0.0])
LEFTWARD = np.array([0.0, -1.0])
#: Sole corners in the sole frame (the iCub's 0.13 × 0.054 m contact rectangle).
CORNERS = np.array([[0.065, 0.027], [0.065, -0.027], [-0.065, -0.027], [-0.065, 0.027]])


def _goto(goal, heading=None, **parameters) -> WalkingPattern:
    return WalkingPattern.goto(LEFT, RIGHT, goal, heading, StepParameters(**parameters))


def _local(pose: pin.SE3, heading: float) -> np.ndarray:
    """Sole position in the frame of the heading (x forward, y leftward)."""
    c, s = math.cos(heading), math.sin(heading)
    return np.array([[c, s], [-s, c]]) @ pose.translation[:2]


def _corners(pose: pin.SE3) -> np.ndarray:
    rotation = pose.rotation[:2, :2]
    return pose.translation[:2] + CORNERS @ rotation.T


def _inside(points: np.ndarray, polygon: np.ndarray, margin: float = 0.0) -> np.ndarray:
    """Whether each point (n, 2) is inside the convex hull of ``polygon`` by at least ``margin``."""
    hull = ConvexHull(polygon)
    distances = points @ hull.equations[:, :2].T + hull.equations[:, 2]  # ≤ 0 inside
    return np.all(distances <= -margin, axis=1)


def test_forward_walk_steps_count_lengths_and_goal():
    pattern = _goto(START + 0.5 * FORWARD)
    steps = pattern.footsteps
    # 0.5 m at ≤ 0.08 m per step: 7 increments and a closing step
    assert len(steps) == 8
    assert [s.foot for s in steps] == ["left", "right"] * 4
    positions = [START @ FORWARD] + [s.pose.translation[:2] @ FORWARD for s in steps]
    assert np.all(np.diff(positions) <= 0.08 + 1e-12)
    assert np.allclose(np.diff(positions)[:-1], 0.5 / 7)
    assert np.allclose(pattern.final_mid_feet, START + 0.5 * FORWARD, atol=1e-12)
    for step in steps:  # each sole ``side`` from the path, heading unchanged
        assert abs(abs(step.pose.translation[:2] @ LEFTWARD) - 0.05) < 1e-12
        assert abs(math.cos(yaw_of(step.pose.rotation) - HEADING) - 1.0) < 1e-12
        assert (step.pose.translation[:2] @ LEFTWARD > 0) == (step.foot == "left")


def test_backward_walk_mirrors_the_forward_one():
    pattern = _goto(START - 0.3 * FORWARD, length=0.1)
    assert len(pattern.footsteps) == 4
    along = [s.pose.translation[:2] @ FORWARD for s in pattern.footsteps]
    assert np.allclose(np.diff(along), [-0.1, -0.1, 0.0])  # the closing step lands beside
    assert np.allclose(pattern.final_mid_feet, START - 0.3 * FORWARD, atol=1e-12)


@pytest.mark.parametrize("direction, first", [(1.0, "left"), (-1.0, "right")])
def test_sideways_walk_leads_with_the_foot_on_that_side_and_never_crosses(direction, first):
    goal = START + direction * 0.1 * LEFTWARD
    pattern = _goto(goal)
    steps = pattern.footsteps
    assert len(steps) == 5  # 0.1 m at ≤ 0.03 m per step: 4 increments and a closing step
    assert steps[0].foot == first
    poses = {"left": LEFT, "right": RIGHT}
    for step in steps:
        poses[step.foot] = step.pose
        gap = (poses["left"].translation[:2] - poses["right"].translation[:2]) @ LEFTWARD
        assert gap >= 2 * 0.05 - 0.03 - 1e-12  # the feet stay apart (feet 0.054 m wide)
    assert np.allclose(pattern.final_mid_feet, goal, atol=1e-12)


def test_turn_in_place_reaches_the_heading_in_bounded_turns():
    final_heading = HEADING + math.pi / 2
    pattern = _goto(START, final_heading)
    steps = pattern.footsteps
    assert len(steps) == 9  # π/2 at ≤ 0.2 rad per step: 8 increments and a closing step
    assert steps[0].foot == "left"  # turning left (counter-clockwise)
    yaws = np.unwrap([HEADING] + [yaw_of(s.pose.rotation) for s in steps])
    assert np.all(np.abs(np.diff(yaws)) <= 0.2 + 1e-12)
    assert abs(yaws[-1] - final_heading) < 1e-12
    assert np.allclose(pattern.final_mid_feet, START, atol=1e-12)
    for step in steps:  # each sole at ``side`` from the turning point, on its own side
        assert abs(np.linalg.norm(step.pose.translation[:2] - START) - 0.05) < 1e-12


def test_walk_and_turn_together():
    pattern = _goto(START + 0.2 * FORWARD + 0.05 * LEFTWARD, HEADING - 0.5)
    assert np.allclose(pattern.final_mid_feet, START + 0.2 * FORWARD + 0.05 * LEFTWARD, atol=1e-12)
    assert abs(math.cos(yaw_of(pattern.footsteps[-1].pose.rotation) - (HEADING - 0.5)) - 1) < 1e-12
    assert pattern.footsteps[0].foot == "right"  # turning right outweighs the small left shift


def test_no_motion_no_steps():
    pattern = _goto(START)
    assert pattern.footsteps == []
    assert len(pattern.phases) == 1
    assert np.allclose(pattern.zmp_reference(5.0), START)


def test_schedule_times_follow_step_time_and_ratio():
    parameters = dict(step_time=0.8, ratio=0.7, initial_double_support=0.5,
                      final_double_support=0.7)
    pattern = WalkingPattern.goto(LEFT, RIGHT, START + 0.2 * FORWARD, None,
                                  StepParameters(**parameters), start_time=2.0)
    phases = pattern.phases
    assert phases[0].start == 2.0 and abs(phases[0].end - 2.5) < 1e-12
    assert all(abs(a.end - b.start) < 1e-12 for a, b in zip(phases, phases[1:]))
    singles = [p for p in phases if p.is_single_support]
    assert len(singles) == len(pattern.footsteps)
    assert np.allclose([p.end - p.start for p in singles], 0.56)
    doubles = [p for p in phases[1:-1] if not p.is_single_support]
    assert np.allclose([p.end - p.start for p in doubles], 0.24)
    assert abs(phases[-1].end - phases[-1].start - 0.7) < 1e-12
    assert abs(pattern.end_time - (2.5 + len(singles) * 0.8 - 0.24 + 0.7)) < 1e-12
    for step, phase in zip(pattern.footsteps, singles):
        assert phase.swing == step.foot and phase.stance != step.foot
        assert abs(step.time - phase.end) < 1e-12
        on_ground = pattern.feet_on_ground(0.5 * (phase.start + phase.end))
        assert on_ground == {step.foot: False, phase.stance: True}
    assert pattern.feet_on_ground(phases[0].end - 1e-6) == {"left": True, "right": True}


@pytest.mark.parametrize("goal, heading", [
    (START + 0.5 * FORWARD, None), (START + 0.1 * LEFTWARD, None), (START, HEADING + math.pi / 2),
])
def test_zmp_reference_is_smooth_inside_the_supports_from_and_to_mid_feet(goal, heading):
    pattern = _goto(goal, heading)
    dt = 1e-3
    times = np.arange(pattern.start_time, pattern.end_time + dt / 2, dt)
    zmp = pattern.zmp_reference.sample(times)
    assert np.allclose(zmp[0], START, atol=1e-12)
    assert np.allclose(zmp[-1], pattern.final_mid_feet, atol=1e-12)
    # continuous, with a bounded rate (0.17 m in 0.24 s along a quintic: ≤ 1.3 m/s)
    assert np.max(np.linalg.norm(np.diff(zmp, axis=0), axis=1)) / dt < 1.5
    # inside the support polygon: the stance sole in single support, both in double support
    for t, point in zip(times[::10], zmp[::10]):
        poses = {foot: path(t).position for foot, path in pattern.foot_paths.items()}
        on_ground = pattern.feet_on_ground(t)
        corners = np.vstack([_corners(poses[foot]) for foot in poses if on_ground[foot]])
        assert _inside(point[None], corners, margin=0.02)[0]
    for phase in pattern.phases:  # at the stance sole's centre in single support
        if phase.is_single_support:
            middle = 0.5 * (phase.start + phase.end)
            stance = pattern.foot_paths[phase.stance](middle).position.translation[:2]
            assert np.allclose(pattern.zmp_reference(middle), stance, atol=1e-12)


def test_zmp_window_samples_ahead_and_holds_beyond_the_end():
    assert isinstance(_goto(START).zmp_reference, ZMPReference)
    pattern = _goto(START + 0.2 * FORWARD)
    window = pattern.zmp_reference.window(1.2, 50, 0.01)
    assert window.shape == (50, 2)
    assert np.allclose(window[7], pattern.zmp_reference(1.28), atol=1e-12)  # t + 8 dt
    beyond = pattern.zmp_reference.window(pattern.end_time - 0.5, 200, 0.01)
    assert np.allclose(beyond[-100:], pattern.final_mid_feet, atol=1e-12)


@pytest.mark.parametrize("field, value", [
    ("length", 0.0), ("side", -0.1), ("step_time", math.inf), ("ratio", 1.0), ("ratio", 0.0),
    ("height", -0.01), ("starting_foot", "middle"), ("turn", 0.0),
])
def test_bad_step_parameters_are_refused_by_name(field, value):
    with pytest.raises(ConfigError, match=field):
        StepParameters(**{field: value})


def test_bad_goal_is_refused():
    with pytest.raises(DimensionError, match="goal"):
        _goto([0.1, 0.2, 0.3])
