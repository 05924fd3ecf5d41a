"""The walking behaviour: its tasks, and the contacts it opens and closes at each step."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from wbc.exceptions import ConfigError, UnknownNameError
from wbc.model.icub import FOOT_CONTACTS, root_on_floor
from wbc.tasks import ContactSwitch, StepParameters, Walking, ZMPPreviewTask


class ContactRecorder:
    """A ContactSwitch that remembers which contacts are open."""

    def __init__(self) -> None:
        self.open: set[str] = set()
        self.calls: list[tuple[str, str]] = []

    def open_contact(self, name: str) -> None:
        self.open.add(name)
        self.calls.append(("open", name))

    def close_contact(self, name: str) -> None:
        self.open.discard(name)
        self.calls.append(("close", name))


@pytest.fixture
def walking(icub) -> Walking:
    q = icub.configuration(root=root_on_floor())
    icub.update(q, np.zeros(icub.nv))
    return Walking(icub, 0.01, parameters=StepParameters(length=0.1))


def test_tasks_and_defaults(walking, icub):
    com, left, right = walking.tasks
    assert isinstance(com, ZMPPreviewTask) and com.components == ("x", "y")
    assert (left.frame, right.frame) == ("l_sole", "r_sole")
    assert left.servo.kp == 150.0 and abs(left.servo.kd - 2 * np.sqrt(150.0)) < 1e-12
    assert not left.active and not right.active
    # pendulum height: the CoM above the soles (the soles are on z = 0)
    assert abs(walking.preview.com_height - icub.com()[2]) < 1e-6
    assert walking.preview.n_preview == 170
    # before any goto the CoM is held over the mid-feet point
    mid_feet = 0.5 * (icub.frame_position("l_sole") + icub.frame_position("r_sole"))[:2]
    assert np.allclose(com.reference.window(0.0, 3, 0.01), mid_feet)
    assert isinstance(ContactRecorder(), ContactSwitch)


def test_contacts_open_at_lift_off_and_close_at_touch_down(walking, icub):
    start = 0.5 * (icub.frame_position("l_sole") + icub.frame_position("r_sole"))[:2]
    pattern = walking.goto(start + [-0.3, 0.0], t=0.5)
    assert walking.com_task.reference is pattern.zmp_reference
    recorder = ContactRecorder()
    dt = 0.01
    swinging_steps = {"left": 0, "right": 0}
    for t in np.arange(0.0, pattern.end_time + 0.5, dt):
        walking.update(t, recorder)
        phase = pattern.phase_at(t)
        swing = phase.swing if phase.start <= t + 1e-9 else None
        expected = set(FOOT_CONTACTS[walking.soles[swing]]) if swing else set()
        assert recorder.open == expected, t
        for foot, task in walking.foot_tasks.items():
            assert task.active == (foot == swing)
            swinging_steps[foot] += task.active
    kinds = [(e.foot, e.kind) for e in walking.events]
    feet = [step.foot for step in pattern.footsteps]
    assert kinds == [pair for foot in feet for pair in ((foot, "lift_off"), (foot, "touch_down"))]
    singles = [p for p in pattern.phases if p.is_single_support]
    for lift_off, phase in zip(walking.events[::2], singles):
        assert phase.start - 1e-9 <= lift_off.time < phase.start + dt - 1e-9
    # each swing lasts ratio × step time = 0.56 s: 56 control steps
    assert swinging_steps == {foot: 56 * feet.count(foot) for foot in ("left", "right")}
    assert walking.finished(pattern.end_time) and not walking.finished(pattern.end_time - dt)


def test_goto_during_a_swing_is_refused(walking, icub):
    start = 0.5 * (icub.frame_position("l_sole") + icub.frame_position("r_sole"))[:2]
    pattern = walking.goto(start + [-0.2, 0.0])
    walking.update(pattern.phases[1].start + 0.1, ContactRecorder())
    with pytest.raises(ConfigError, match="swing"):
        walking.goto(start)


def test_names_are_checked(icub):
    icub.update(icub.configuration(root=root_on_floor()), np.zeros(icub.nv))
    with pytest.raises(UnknownNameError, match="l_heel"):
        Walking(icub, 0.01, soles={"left": "l_heel", "right": "r_sole"})
    with pytest.raises(ConfigError, match="feet"):
        Walking(icub, 0.01, sole_contacts={"left": ("lf1",)})


def test_swing_task_follows_the_pattern(walking, icub):
    start = 0.5 * (icub.frame_position("l_sole") + icub.frame_position("r_sole"))[:2]
    pattern = walking.goto(start + [-0.2, 0.0])
    first = pattern.footsteps[0]
    task = walking.foot_tasks[first.foot]
    landing = task.goal(icub, first.time + 1.0).position
    assert isinstance(landing, pin.SE3)
    assert np.allclose(landing.homogeneous, first.pose.homogeneous)
