"""The actions' behaviours on a built scene (no run): acting, grasps, carry, push, step."""

from __future__ import annotations

import typing

import numpy as np
import pinocchio as pin
import pytest

from wbc.decision.config import ActionConfig
from wbc.decision.kinds import KINDS
from wbc.exceptions import ConfigError

GRASP = ["l_grasp", "r_grasp", "l_grasp1", "l_grasp2", "l_grasp3", "r_grasp1", "r_grasp2",
         "r_grasp3"]


def _action(run, kind: str, threshold: float = 0.5, **options):
    return KINDS[kind](f"test_{kind}", ActionConfig(kind=kind, options=options), run, threshold)


def test_an_action_acts_once_its_interest_has_persisted(box_scene):
    action = _action(box_scene, "stand", persist=0.3)
    action.track(0.0, 0.6)
    assert not action.ready(0.2, 0.6)
    action.track(0.3, 0.6)
    assert action.ready(0.3, 0.6) and not action.ready(0.3, 0.4)
    action.done(0.3)  # having acted, it waits anew
    assert not action.ready(0.5, 0.6) and action.ready(0.6, 0.6)
    action.track(0.7, 0.4)  # the interest fell below the threshold: the clock stops
    action.track(0.8, 0.9)
    assert not action.ready(1.0, 0.9) and action.ready(1.1, 0.9)
    with pytest.raises(ConfigError, match="'persist' must be ≥ 0 s"):
        _action(box_scene, "stand", persist=-1.0)


def test_closures_are_switched_where_they_exist(box_scene):
    release = _action(box_scene, "release", closures=GRASP)
    release.switch(["l_grasp", "l_grasp1"], close=True)  # the LQP's weld, a simulator point
    assert box_scene.controller.contact("l_grasp").closed
    assert box_scene.scene.closures["l_grasp1"].is_enabled()
    assert not box_scene.controller.contact("r_grasp").closed
    with pytest.raises(ConfigError, match="no contact or closure 'l_grsp'"):
        release.switch(["l_grsp"], close=True)


def test_a_grab_is_over_when_its_closures_open(box_scene):
    grab = _action(box_scene, "grab", hands={"grab_l_hand": "box_l1", "grab_r_hand": "box_r1"},
                   closures=GRASP)
    grab.switch(GRASP, close=True)
    grab.grabbed = True
    grab.update(0.0, 1.0, {}, {"dHandBoxRate": 0.0})
    assert grab.state()["hasGrabbed"] == 1.0
    _action(box_scene, "release", closures=GRASP).switch(GRASP, close=False)
    grab.update(0.01, 1.0, {}, {"dHandBoxRate": 0.0})
    assert grab.state()["hasGrabbed"] == 0.0


def _move_box(run, dx: float) -> None:
    q = run.world.q
    q[run.model.q_slice("box_joint").start] += dx
    run.world.q = q
    run.model.update(q, run.world.v)


def test_a_grab_plans_a_minimum_jerk_reach_and_plans_again_when_the_box_moves(box_scene):
    run = box_scene
    grab = _action(run, "grab", hands={"grab_l_hand": "box_l1", "grab_r_hand": "box_r1"},
                   closures=GRASP, duration=1.5, replan=0.01)
    task = run.controller.task("grab_l_hand")
    start = run.model.frame_placement("l_hand_handle1")
    grab.update(0.0, 1.0, {}, {"dHandBoxRate": -0.1})
    assert task.goal(run.model, 0.0).position.isApprox(start, 1e-9)  # from the hand …
    goal = task.goal(run.model, 1.5).position  # … to the handle in 1.5 s
    assert goal.isApprox(run.model.frame_placement("box_l1"), 1e-9)
    _move_box(run, -0.005)  # 5 mm: the plan stands
    grab.update(0.1, 1.0, {}, {"dHandBoxRate": -0.1})
    assert task.goal(run.model, 1.5).position.isApprox(goal, 1e-12)
    _move_box(run, -0.015)  # 2 cm from the plan: planned again from the hand, 1.5 s more
    grab.update(0.2, 1.0, {}, {"dHandBoxRate": -0.1})
    moved = run.model.frame_placement("box_l1")
    assert np.linalg.norm(moved.translation - goal.translation) == pytest.approx(0.02, abs=1e-9)
    assert task.goal(run.model, 1.7).position.isApprox(moved, 1e-9)
    assert task.goal(run.model, 0.2).position.isApprox(start, 1e-9)


def test_a_carry_lifts_moves_and_sets_the_box_down_at_its_target(box_scene):
    run = box_scene
    target = np.array([-0.58, 0.0, 0.595])
    carry = _action(run, "carry", hands=["carry_l_hand", "carry_r_hand"], target=target.tolist(),
                    clearance=0.05, durations=[1.0, 2.0, 1.0], tolerance=0.02)
    box = run.model.frame_placement("box")
    hand = run.model.frame_placement("l_hand_handle1")
    carry.track(0.0, 1.0)
    carry.update(0.0, 1.0, {}, {})
    task = run.controller.task("carry_l_hand")
    up = task.goal(run.model, 1.0).position.translation
    np.testing.assert_allclose(up, hand.translation + [0.0, 0.0, 0.05], atol=1e-12)
    over = task.goal(run.model, 3.0).position.translation
    np.testing.assert_allclose(over, hand.translation + target - box.translation + [0, 0, 0.05],
                               atol=1e-12)
    end = task.goal(run.model, 4.5).position
    assert end.isApprox(pin.SE3(box.rotation, target) * box.actInv(hand), 1e-12)
    assert carry.state() == {"hasCarried": 0.0, "isPlaced": 0.0}
    _move_box(run, target[0] - box.translation[0] + 0.015)  # 1.5 cm short: in place
    assert carry.state()["isPlaced"] == 1.0
    with pytest.raises(ConfigError, match="'durations' must be three positive times"):
        _action(run, "carry", hands=["carry_l_hand"], durations=[1.0, 2.0])


def test_a_corrective_step_goes_toward_the_loaded_com(box_scene):
    step = _action(box_scene, "make_step", length=0.08)
    percepts = {"feetX": -0.2, "feetY": 0.0, "comX": -0.23, "comY": 0.04}
    np.testing.assert_allclose(step.target({"toward": "critical"}, percepts),
                               [-0.2 - 0.08 * 0.6, 0.08 * 0.8], atol=1e-12)
    assert step.state()["stepAge"] > 1e5  # no step yet


def test_get_up_rises_only_with_a_com_task_that_controls_z(box_scene):
    with pytest.raises(ConfigError, match="option 'height' needs the CoM task 'balance_com'"):
        _action(box_scene, "get_up", com_task="balance_com", height=0.47,
                seat_contacts=["l_gluteal"])


def test_a_push_reaches_with_the_nearer_hand_the_other_left_to_the_posture(door_scene):
    run = door_scene
    push = _action(run, "push", hands={"push_l_hand": ["l_knob"], "push_r_hand": ["r_knob"]},
                   handle="knob", duration=1.5)
    state = push.state()
    middle = np.mean([run.model.frame_position(f)[:2] for f in run.config.decision.feet], axis=0)
    assert state["dFeetHandle"] == pytest.approx(
        float(np.linalg.norm(run.model.frame_position("knob")[:2] - middle)), abs=1e-12)
    run.controller.task("push_r_hand").weight = 0.1  # as the engine sets it: β δ*
    push.track(0.0, 1.0)
    push.update(0.0, 1.0, {}, {})
    assert push.hand == "push_l_hand"  # the knob is ahead on the left
    assert run.controller.task("push_r_hand").weight == 0.0
    goal = run.controller.task("push_l_hand").goal(run.model, 1.5).position
    np.testing.assert_allclose(goal.translation, run.model.frame_position("knob"), atol=1e-12)
    assert push.state()["isPushing"] == 0.0  # reaching, not yet holding


def test_every_kind_of_the_rules_schema_builds_an_action():
    kinds = set(typing.get_args(ActionConfig.model_fields["kind"].annotation))
    assert kinds == set(KINDS)
