"""The iCub's actions (thesis Table 4.3): what each does with its goal's parameters.

An action's tasks get ω = β δ* from the engine (Eq. 4.2); the action itself sets the
goals of those tasks, starts behaviours when its interest δ* exceeds the engine's
threshold, and monitors its completion and problems, which it exposes as percepts
(``isWalking``, ``hasArrived``, ``hasGrabbed``, ``ProblemGrab``, ``isStepping``,
``stepCompletion``, ``isUp``, ``hasLifted``, ``hasReleased``).

The walking tasks are shared by ``walk`` and ``make_step`` (both move the feet with the
one walking behaviour): their weight is the larger of the two actions' β δ*.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from wbc.config import FrameTarget
from wbc.decision.config import ActionConfig
from wbc.exceptions import ConfigError

if TYPE_CHECKING:
    from wbc.scenarios.experiment import Experiment


class Action:
    """Base: no behaviour beyond the weights of its tasks (``stand``, ``sit``)."""

    provides: tuple[str, ...] = ()

    def __init__(self, name: str, config: ActionConfig, run: Experiment, threshold: float) -> None:
        self.name, self.kind = name, config.kind
        self.options: dict[str, Any] = dict(config.options)
        self.run, self.threshold = run, threshold
        self.log: list[tuple[float, str]] = []

    def option(self, key: str, default: Any = None) -> Any:
        if default is None and key not in self.options:
            raise ConfigError(f"decision action {self.name!r} ({self.kind}) needs option {key!r}")
        return self.options.get(key, default)

    def update(self, t: float, interest: float, parameters: dict, percepts: dict) -> None:
        """Called every step after the election, with δ* and the elected goal's parameters."""

    def state(self) -> dict[str, float]:
        return {}

    def note(self, t: float, message: str) -> None:
        self.log.append((float(t), message))


class Balance(Action):
    """Keep the CoM (task ``com_task``, x y) above the middle of the feet."""

    def update(self, t, interest, parameters, percepts):
        task = self.run.controller.task(self.option("com_task"))
        goal = task.goal(self.run.model, t).position
        middle = np.array([percepts["feetX"], percepts["feetY"]])
        if goal.size >= 2 and np.linalg.norm(goal[:2] - middle) > 1e-4:
            target = self.run.model.com().copy()
            target[:2] = middle
            task.set_target(target)


class GetUp(Action):
    """CoM forward above the feet; the seat contacts open once it is there (§3.1.1)."""

    provides = ("isUp",)

    def __init__(self, *args) -> None:
        super().__init__(*args)
        self.up = False

    def update(self, t, interest, parameters, percepts):
        if self.up or interest < self.threshold:
            return
        task = self.run.controller.task(self.option("com_task"))
        target = self.run.model.com().copy()
        target[:2] = [percepts["feetX"], percepts["feetY"]]
        task.set_target(target)
        if percepts["dCoMinCH"] >= float(self.options.get("margin", 0.01)):
            for name in self.option("seat_contacts"):
                self.run.controller.open_contact(name)
                interaction = self.run.scene.interaction(name)
                if interaction is not None:
                    interaction.disable()
            self.up = True
            self.note(t, "seat contacts opened")

    def state(self):
        return {"isUp": float(self.up)}


class Walk(Action):
    """Walk to a goal: ``parameters`` {goal: [x, y]} or {toward: <frame>, distance: d} (the
    mid-feet point ``distance`` short of the frame, on the line from the robot)."""

    provides = ("isWalking", "hasArrived")

    def __init__(self, *args) -> None:
        super().__init__(*args)
        self.goal: np.ndarray | None = None
        self.walking_started = False
        self.arrived = False

    def target(self, parameters: dict, percepts: dict) -> np.ndarray:
        if "goal" in parameters:
            return np.array(parameters["goal"], dtype=float)
        frame = parameters.get("toward")
        if frame is None:
            raise ConfigError(f"decision action {self.name!r}: its goal needs 'goal' or 'toward'")
        point = self.run.model.frame_position(frame)[:2]
        feet = np.array([percepts["feetX"], percepts["feetY"]])
        direction = point - feet
        length = float(np.linalg.norm(direction))
        stop = float(parameters.get("distance", 0.3))
        return feet if length <= stop else feet + direction * (1.0 - stop / length)

    def update(self, t, interest, parameters, percepts):
        walking = self.run.walking
        if walking is None:
            raise ConfigError(f"decision action {self.name!r} needs the experiment's 'walking'")
        if self.walking_started and walking.finished(t):
            self.walking_started = False
            tolerance = float(self.options.get("arrival", 0.05))
            feet = np.array([percepts["feetX"], percepts["feetY"]])
            self.arrived = bool(np.linalg.norm(feet - self.goal) <= tolerance)
            self.note(t, f"walk ended {'at' if self.arrived else 'short of'} its goal")
        if (interest >= self.threshold and not self.walking_started and not self.arrived
                and walking.finished(t) and all(walking.on_ground.values())):
            self.goal = self.target(parameters, percepts)
            walking.goto(self.goal, t=t)
            self.walking_started = True
            self.note(t, f"walk to ({self.goal[0]:.3f}, {self.goal[1]:.3f})")

    def state(self):
        return {"isWalking": float(self.walking_started), "hasArrived": float(self.arrived)}


class MakeStep(Walk):
    """One corrective step of ``length`` toward a frame (``toward``) or away from the
    critical border of the support polygon (``toward: critical``)."""

    provides = ("isStepping", "stepCompletion", "stepsMade")

    def __init__(self, *args) -> None:
        super().__init__(*args)
        self.start_time = self.end_time = None
        self.completed = 0

    def target(self, parameters, percepts):
        feet = np.array([percepts["feetX"], percepts["feetY"]])
        length = float(parameters.get("length", self.options.get("length", 0.05)))
        toward = parameters.get("toward", "critical")
        if toward == "critical":
            direction = self.run.model.com()[:2] - feet  # the CoM leans toward the border
        else:
            direction = self.run.model.frame_position(toward)[:2] - feet
        norm = float(np.linalg.norm(direction))
        return feet if norm < 1e-9 else feet + length * direction / norm

    def update(self, t, interest, parameters, percepts):
        before = self.walking_started
        super().update(t, interest, parameters, percepts)
        walking = self.run.walking
        if self.walking_started and not before:
            self.start_time, self.end_time = t, walking.pattern.end_time
        if before and not self.walking_started:
            self.completed += 1
            self.arrived = False  # another step may be needed later
        self.progress = 0.0
        if self.walking_started and self.end_time > self.start_time:
            self.progress = min(max((t - self.start_time) / (self.end_time - self.start_time), 0.0), 1.0)

    def state(self):
        return {"isStepping": float(self.walking_started),
                "stepCompletion": float(getattr(self, "progress", 0.0)),
                "stepsMade": float(self.completed)}


class Grab(Action):
    """Hands to their box frames (options ``hands``: {task: box frame}); the closures
    (``closures``) close in the controller and the simulator once every hand frame is
    within ``reach`` of its box frame. ProblemGrab rises when the hands stop approaching
    (|ḋ| below ``stall_rate`` for ``stall_time``) while the interest is high."""

    provides = ("hasGrabbed", "ProblemGrab")

    def __init__(self, *args) -> None:
        super().__init__(*args)
        self.grabbed = False
        self.problem = False
        self._stalled_since: float | None = None

    def update(self, t, interest, parameters, percepts):
        if self.grabbed or interest <= 0.0:
            self._stalled_since = None
            return
        from wbc.scenarios.control import set_task_goal

        hands = self.option("hands")
        model, controller = self.run.model, self.run.controller
        for task_name, frame in hands.items():
            set_task_goal(controller.task(task_name), FrameTarget(frame=frame), model, t,
                          self.run.posture)
        reach = float(self.options.get("reach", 0.005))
        gaps = [float(np.linalg.norm(model.frame_position(controller.task(n).frame)
                                     - model.frame_position(f))) for n, f in hands.items()]
        if max(gaps) <= reach:
            for name in self.option("closures"):
                controller.close_contact(name)
                interaction = self.run.scene.interaction(name)
                if interaction is not None:
                    interaction.enable()
            self.grabbed, self.problem = True, False
            self.note(t, f"closures closed (hands within {max(gaps) * 1e3:.1f} mm)")
            return
        rate, stall = percepts["dHandBoxRate"], float(self.options.get("stall_rate", 0.002))
        if interest >= self.threshold and abs(rate) < stall and max(gaps) > reach:
            self._stalled_since = t if self._stalled_since is None else self._stalled_since
            if not self.problem and t - self._stalled_since >= float(self.options.get("stall_time", 0.5)):
                self.problem = True
                self.note(t, f"no progress: hands {max(gaps) * 1e3:.0f} mm from the box")
        else:
            self._stalled_since = None

    def clear_problem(self) -> None:
        self.problem = False
        self._stalled_since = None

    def state(self):
        return {"hasGrabbed": float(self.grabbed), "ProblemGrab": float(self.problem)}


class Lift(Action):
    """Raise the hands' goals by ``height`` over ``duration`` (options ``hands``: tasks)."""

    provides = ("hasLifted",)

    def __init__(self, *args) -> None:
        super().__init__(*args)
        self.lifted = False
        self.end = math.inf

    def update(self, t, interest, parameters, percepts):
        if self.lifted or interest < self.threshold:
            return
        from wbc.scenarios.control import set_task_goal

        height = float(parameters.get("height", self.options.get("height", 0.1)))
        duration = float(self.options.get("duration", 1.0))
        offset = np.array(parameters.get("offset", [0.0, 0.0, height]), dtype=float)
        for task_name in self.option("hands"):
            set_task_goal(self.run.controller.task(task_name),
                          FrameTarget(position=offset.tolist(), relative=True, duration=duration),
                          self.run.model, t, self.run.posture)
        self.lifted, self.end = True, t + duration
        self.note(t, f"lift by {offset.tolist()} m in {duration:g} s")

    def state(self):
        return {"hasLifted": float(self.lifted and self.run.world.t >= self.end)}


class Release(Action):
    """Open the closures (``closures``) in the controller and the simulator: drop or put down."""

    provides = ("hasReleased",)

    def __init__(self, *args) -> None:
        super().__init__(*args)
        self.released = False

    def update(self, t, interest, parameters, percepts):
        if self.released or interest < self.threshold:
            return
        for name in self.option("closures"):
            self.run.controller.open_contact(name)
            interaction = self.run.scene.interaction(name)
            if interaction is not None:
                interaction.disable()
        self.released = True
        self.note(t, "closures opened")

    def state(self):
        return {"hasReleased": float(self.released)}


KINDS: dict[str, type[Action]] = {
    "balance": Balance, "stand": Action, "sit": Action, "walk": Walk, "get_up": GetUp,
    "grab": Grab, "lift": Lift, "make_step": MakeStep, "release": Release,
}
