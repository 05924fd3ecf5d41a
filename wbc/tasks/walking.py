"""The walking behaviour (§2.3.4.2, §3.1.2, appendix B.2.3): CoM, swing feet, contacts.

One :class:`Walking` owns three tasks: the CoM (x, y) task of ZMP preview control
(:class:`~wbc.tasks.zmp_preview.ZMPPreviewTask`, Eq. 2.44) following the pattern's ZMP
reference, and one :class:`~wbc.tasks.FrameTask` per sole (PD, Kp = 150 s⁻² by default)
along its :class:`~wbc.tasks.swing_trajectory.FootPath`. A sole's task is active only
while it swings: on the ground the sole is held by its closed contacts. The contact
schedule is applied by :meth:`Walking.update` through anything with
``open_contact(name)`` / ``close_contact(name)`` (a :class:`ContactSwitch`, e.g. the LQP
controller): the swing sole's contacts open at lift-off and close at touch-down.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np

from wbc.exceptions import ConfigError, UnknownNameError
from wbc.tasks.frame_task import FrameTask
from wbc.tasks.walking_pattern import FEET, StepParameters, WalkingPattern
from wbc.tasks.zmp_preview import ConstantZMP, ZMPPreviewController, ZMPPreviewTask

if TYPE_CHECKING:
    from wbc.model import RobotModel
    from wbc.tasks.task import Task

#: The iCub's soles and their contact points (``wbc.model.icub``).
ICUB_SOLES: dict[str, str] = {"left": "l_sole", "right": "r_sole"}
ICUB_SOLE_CONTACTS: dict[str, tuple[str, ...]] = {
    "left": ("lf1", "lf2", "lf3", "lf4"),
    "right": ("rf1", "rf2", "rf3", "rf4"),
}


@runtime_checkable
class ContactSwitch(Protocol):
    """What the walking needs from a controller to apply its contact schedule."""

    def open_contact(self, name: str) -> None: ...

    def close_contact(self, name: str) -> None: ...


@dataclass(frozen=True)
class ContactEvent:
    """A change of the contact schedule: ``foot``, ``"lift_off"``/``"touch_down"``, ``time`` [s]."""

    time: float
    foot: str
    kind: str


class Walking:
    """Walk to goals with ZMP preview control of the CoM and swing-foot tracking.

    The model must be updated at the robot's current state when the behaviour is built
    and when :meth:`goto` is called (the sole poses and the CoM height are read there).

    Args:
        model: the robot model.
        dt: control period [s] (the preview's sampling period).
        parameters: default :class:`StepParameters` of :meth:`goto`.
        com_height: h of the pendulum [m]; default the current CoM height above the soles.
        horizon: preview horizon H [s].
        jerk_weight: R of Eq. 2.44 ("QonR").
        tracking, com_kp: :class:`ZMPPreviewTask` tracking (``"measured"``, the thesis's,
            or ``"model"`` with a PD of stiffness ``com_kp`` [s⁻²]).
        foot_kp, foot_kd: PD of the swing-sole tasks [s⁻², s⁻¹] (Kd default 2√Kp).
        weight: ω of the CoM and feet tasks (the thesis's "walk task" weight).
        soles: {``"left"``/``"right"``: sole frame name}.
        sole_contacts: {``"left"``/``"right"``: names of that sole's controller contacts}.
        name: prefix of the task names.
        homogenization, normalization: K_H and K_N of the CoM and feet tasks (:class:`Task`).
    """

    def __init__(
        self,
        model: RobotModel,
        dt: float,
        *,
        parameters: StepParameters | None = None,
        com_height: float | None = None,
        horizon: float = 1.7,
        jerk_weight: float = 1e-6,
        tracking: str = "measured",
        com_kp: float = 0.0,
        foot_kp: float = 150.0,
        foot_kd: float | None = None,
        weight: float = 1.0,
        soles: Mapping[str, str] | None = None,
        sole_contacts: Mapping[str, Sequence[str]] | None = None,
        name: str = "walk",
        homogenization: str = "identity",
        normalization: str = "identity",
    ) -> None:
        self.model = model
        self.soles = dict(soles or ICUB_SOLES)
        contacts = sole_contacts or ICUB_SOLE_CONTACTS
        self.sole_contacts = {foot: tuple(names) for foot, names in contacts.items()}
        for label, mapping in (("soles", self.soles), ("sole_contacts", self.sole_contacts)):
            if set(mapping) != set(FEET):
                raise ConfigError(
                    f"walking {label} must name exactly the feet {FEET}, got {sorted(mapping)}")
        for sole in self.soles.values():
            if not model.has_frame(sole):
                raise UnknownNameError("frame", sole, model.frame_names)
        self.parameters = parameters or StepParameters()
        poses = self.sole_poses()
        ground = 0.5 * (poses["left"].translation[2] + poses["right"].translation[2])
        height = float(model.com()[2] - ground) if com_height is None else float(com_height)
        self.preview = ZMPPreviewController(dt, height, horizon, jerk_weight)
        mid_feet = 0.5 * (poses["left"].translation[:2] + poses["right"].translation[:2])
        scaling = dict(homogenization=homogenization, normalization=normalization)
        self.com_task = ZMPPreviewTask(f"{name}_com", self.preview, ConstantZMP(mid_feet),
                                       tracking=tracking, kp=com_kp, weight=weight, **scaling)
        self.foot_tasks = {
            foot: FrameTask(f"{name}_{sole}", sole, kp=foot_kp, kd=foot_kd, weight=weight,
                            active=False, **scaling)
            for foot, sole in self.soles.items()
        }
        self.pattern: WalkingPattern | None = None
        self.on_ground = dict.fromkeys(FEET, True)
        self.events: list[ContactEvent] = []

    @property
    def tasks(self) -> list[Task]:
        """The behaviour's tasks, to give to the controller: CoM, left sole, right sole."""
        return [self.com_task, *self.foot_tasks.values()]

    def sole_poses(self) -> dict:
        """{foot: world pose of its sole} at the model's last update."""
        return {foot: self.model.frame_placement(sole) for foot, sole in self.soles.items()}

    def goto(self, goal, heading: float | None = None, t: float = 0.0,
             parameters: StepParameters | None = None) -> WalkingPattern:
        """Plan and start a walk at time ``t`` [s] to the mid-feet point ``goal`` (2,) [m].

        ``heading``: final yaw of the soles [rad] (None keeps the current one). Both feet
        must be on the ground (no walk under way).
        """
        if not all(self.on_ground.values()):
            raise ConfigError("goto during a swing: wait until both feet are on the ground")
        poses = self.sole_poses()
        self.pattern = WalkingPattern.goto(poses["left"], poses["right"], goal, heading,
                                           parameters or self.parameters, start_time=t)
        self.com_task.set_reference(self.pattern.zmp_reference)
        for foot, task in self.foot_tasks.items():
            task.set_trajectory(self.pattern.foot_paths[foot])
        return self.pattern

    def finished(self, t: float) -> bool:
        """Whether the walk (if any) is over at ``t`` [s]."""
        return self.pattern is None or t >= self.pattern.end_time

    def update(self, t: float, contacts: ContactSwitch) -> list[ContactEvent]:
        """Apply the contact schedule at ``t`` [s], before the controller's step.

        Opens the contacts of a sole that lifts off and activates its task; closes them
        at touch-down and deactivates the task. Returns the events of this call.
        """
        if self.pattern is None:
            return []
        events = []
        for foot, on_ground in self.pattern.feet_on_ground(t).items():
            if on_ground == self.on_ground[foot]:
                continue
            switch = contacts.close_contact if on_ground else contacts.open_contact
            for name in self.sole_contacts[foot]:
                switch(name)
            self.foot_tasks[foot].active = not on_ground
            self.on_ground[foot] = on_ground
            events.append(ContactEvent(float(t), foot, "touch_down" if on_ground else "lift_off"))
        self.events.extend(events)
        return events
