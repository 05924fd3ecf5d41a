"""Events of an experiment: triggers on the state, actions on the controller and the world.

Each step, before the controller runs, every event not yet fired whose ``after`` event
has fired checks its trigger at the current state; once it holds, the event fires
``delay`` seconds later (once). Actions move task weights by the logarithmic law of
Eq. 2.50 or tasks between priority levels, set goals, (de)activate tasks, open or close
contacts and closures in the controller and/or the simulator, raise flags (possibly
later), or start a walk. This expresses sequences such as the thesis's stand-up
(§3.1.1): when the CoM projection enters the feet's polygon, release the seat, then
ramp the postures.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from wbc.config import (
    ActivateAction,
    ClearFlagAction,
    CloseAction,
    ContactForceTrigger,
    DeactivateAction,
    DistanceTrigger,
    Event,
    FlagAction,
    FlagTrigger,
    GoalAction,
    LevelAction,
    OpenAction,
    SupportTrigger,
    TaskErrorTrigger,
    TimeTrigger,
    WalkAction,
    WeightAction,
)
from wbc.lqp import LQPController
from wbc.model import RobotModel
from wbc.model.support import SupportPolygon
from wbc.scenarios.control import set_task_goal, walk_target, weight_transition
from wbc.scenarios.scene import Scene
from wbc.tasks import AccelerationTask, Walking

#: Slack on time comparisons [s] (a trigger at t fires at the step starting at t).
TIME_TOLERANCE = 1e-9


@dataclass
class FiredEvent:
    t: float
    event: str
    actions: list[str] = field(default_factory=list)

    def as_dict(self) -> dict:
        return {"t": self.t, "event": self.event, "actions": self.actions}


def task_error(task, model: RobotModel, t: float) -> float:
    """‖ε‖ of an acceleration task to its goal at ``t`` (NaN for other tasks)."""
    if not isinstance(task, AccelerationTask):
        return float("nan")
    return float(np.linalg.norm(task.compute_error(model, task.goal(model, t).position)))


class EventEngine:
    """Runs the config's events on ``controller`` and ``scene`` (module docstring).

    Args:
        events: the config's events, in order.
        model, scene, controller: what triggers read and actions change.
        walking: the walking behaviour, for ``walk`` actions.
        posture: the initial joint angles {joint: rad}, the base of joint-task goals.
    """

    def __init__(self, events: list[Event], model: RobotModel, scene: Scene,
                 controller: LQPController, walking: Walking | None,
                 posture: dict[str, float]) -> None:
        self.events = list(events)
        self.model, self.scene, self.controller = model, scene, controller
        self.walking = walking
        self.posture = posture
        self.flags: dict[str, float] = {}
        self._pending_flags: list[tuple[float, str]] = []
        self._due: dict[str, float] = {}
        self.fired: dict[str, float] = {}
        self.log: list[FiredEvent] = []
        #: (mid-feet goal [m] (2,), final heading [rad]) of each walk started.
        self.walk_goals: list[tuple[np.ndarray, float]] = []

    def update(self, t: float) -> list[FiredEvent]:
        """Check and fire events at ``t`` [s] (model updated at the current state)."""
        for due, flag in list(self._pending_flags):
            if due <= t + TIME_TOLERANCE:
                self.flags[flag] = t
                self._pending_flags.remove((due, flag))
        fired = []
        for event in self.events:
            if event.name in self.fired:
                continue
            if event.after is not None and event.after not in self.fired:
                continue
            if event.name not in self._due and self._holds(event, t):
                self._due[event.name] = t + event.delay
            if event.name in self._due and self._due[event.name] <= t + TIME_TOLERANCE:
                fired.append(self._fire(event, t))
        return fired

    # --- triggers ------------------------------------------------------------------------

    def _holds(self, event: Event, t: float) -> bool:
        when, model = event.when, self.model
        if isinstance(when, TimeTrigger):
            return t >= when.time - TIME_TOLERANCE
        if isinstance(when, FlagTrigger):
            return when.flag in self.flags
        if isinstance(when, SupportTrigger):
            corners = np.array([model.frame_position(f) for f in when.com_inside])
            polygon = SupportPolygon.from_points(corners)
            return bool(polygon.signed_distance(model.com()[:2]) >= when.margin)
        if isinstance(when, TaskErrorTrigger):
            return task_error(self.controller.task(when.task_error), model, t) < when.below
        if isinstance(when, ContactForceTrigger):
            return all(self.scene.contacts[n].normal_force < when.below for n in when.contact_force)
        if isinstance(when, DistanceTrigger):
            a, b = (model.frame_position(f) for f in when.distance)
            return float(np.linalg.norm(a - b)) < when.below
        raise TypeError(f"unknown trigger {when!r}")

    # --- actions -------------------------------------------------------------------------

    def _fire(self, event: Event, t: float) -> FiredEvent:
        record = FiredEvent(float(t), event.name)
        for action in event.do:
            record.actions.append(self._act(action, t))
        self.fired[event.name] = t
        self.log.append(record)
        return record

    def _act(self, action, t: float) -> str:
        controller = self.controller
        if isinstance(action, WeightAction):
            task = controller.task(action.weight)
            if action.duration > 0.0:
                task.weight = weight_transition(task.weight_at(t), action.value, t, action.duration)
            else:
                task.weight = action.value
            return f"weight {action.weight} → {action.value:g} in {action.duration:g} s"
        if isinstance(action, LevelAction):
            controller.task(action.level).level = action.value
            return f"level {action.level} → {action.value}"
        if isinstance(action, GoalAction):
            set_task_goal(controller.task(action.goal), action.target, self.model, t, self.posture)
            return f"goal {action.goal} ← {action.target}"
        if isinstance(action, ActivateAction):
            controller.activate_task(action.activate)
            return f"activate {action.activate}"
        if isinstance(action, DeactivateAction):
            controller.deactivate_task(action.deactivate)
            return f"deactivate {action.deactivate}"
        if isinstance(action, OpenAction | CloseAction):
            opening = isinstance(action, OpenAction)
            names = action.open if opening else action.close
            for name in names:
                if action.where in ("controller", "both"):
                    (controller.open_contact if opening else controller.close_contact)(name)
                if action.where in ("simulator", "both"):
                    interaction = self.scene.interaction(name)
                    interaction.disable() if opening else interaction.enable()
            return f"{'open' if opening else 'close'} {', '.join(names)} ({action.where})"
        if isinstance(action, FlagAction):
            if action.delay > 0.0:
                self._pending_flags.append((t + action.delay, action.set_flag))
            else:
                self.flags[action.set_flag] = t
            return f"flag {action.set_flag} in {action.delay:g} s"
        if isinstance(action, ClearFlagAction):
            self.flags.pop(action.clear_flag, None)
            return f"clear flag {action.clear_flag}"
        if isinstance(action, WalkAction):
            goal, heading = walk_target(self.walking, action.walk)
            self.walking.goto(goal, heading if action.walk.turn else None, t=t)
            self.walk_goals.append((goal, heading))
            return f"walk to ({goal[0]:.3f}, {goal[1]:.3f}) m, heading {heading:.3f} rad"
        raise TypeError(f"unknown action {action!r}")
