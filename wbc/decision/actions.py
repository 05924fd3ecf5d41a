"""The iCub's actions (thesis Table 4.3): the base class, posture and locomotion.

An action's tasks get ω = β δ* from the engine (Eq. 4.2); the action itself sets the
goals of those tasks, starts behaviours when its interest δ* exceeds the engine's
threshold, and monitors its completion and problems, which it exposes as percepts
(``isWalking``, ``hasArrived``, ``isStepping``, ``stepCompletion``, ``stepsMade``,
``isUp``). The manipulation actions are in :mod:`wbc.decision.manipulation`.

The walking tasks are shared by ``walk``, ``make_step`` and ``reposition`` (all move the
feet with the one walking behaviour): their weight is the largest of these actions'
``walking_weight`` δ*.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from wbc.config import CoMTarget
from wbc.decision.config import ActionConfig
from wbc.exceptions import ConfigError

if TYPE_CHECKING:
    from wbc.scenarios.experiment import Experiment


#: stepAge before any step [s]: longer than any run.
NEVER = 1.0e6


class Action:
    """Base: no behaviour beyond the weights of its tasks (``stand``, ``sit``).

    An action acts (starts a walk, opens its closures, …) once its interest has stayed at
    or above the engine's threshold for ``persist`` [s] (option, default 0: at once): a
    corrective action may wait out a transient.
    """

    provides: tuple[str, ...] = ()

    def __init__(self, name: str, config: ActionConfig, run: Experiment, threshold: float) -> None:
        self.name, self.kind = name, config.kind
        self.options: dict[str, Any] = dict(config.options)
        self.run, self.threshold = run, threshold
        self.log: list[tuple[float, str]] = []
        self.persist = float(self.options.get("persist", 0.0))
        if not self.persist >= 0.0:
            raise ConfigError(f"decision action {self.name!r}: 'persist' must be ≥ 0 s, "
                              f"got {self.persist}")
        self._elected_since: float | None = None

    def track(self, t: float, interest: float) -> None:
        """Note when the interest reached the threshold (the runner calls it every step)."""
        if interest < self.threshold:
            self._elected_since = None
        elif self._elected_since is None:
            self._elected_since = float(t)

    def ready(self, t: float, interest: float) -> bool:
        """Whether the action may act: interest at or above the threshold for ``persist``
        (since it was elected, or since it last finished acting: :meth:`done`)."""
        return (interest >= self.threshold and self._elected_since is not None
                and t - self._elected_since >= self.persist - 1e-9)

    def done(self, t: float) -> None:
        """The action has finished acting at ``t``: acting again needs ``persist`` anew."""
        if self._elected_since is not None:
            self._elected_since = float(t)

    def switch(self, names: list[str], close: bool) -> None:
        """Close (or open) the contacts and closures ``names`` wherever they exist: in the
        controller, in the simulator, or in both (a grasp may be welded in the LQP and held
        by ball-and-socket points in the simulator)."""
        controller, scene = self.run.controller, self.run.scene
        for name in names:
            found = False
            if name in controller.contacts:
                (controller.close_contact if close else controller.open_contact)(name)
                found = True
            interaction = scene.interaction(name)
            if interaction is not None:
                interaction.enable() if close else interaction.disable()
                found = True
            if not found:
                raise ConfigError(f"decision action {self.name!r}: no contact or closure "
                                  f"{name!r} in the controller or the simulator")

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


def com_goal_above_feet(run: Experiment, percepts: dict) -> np.ndarray:
    """The model's CoM goal [m] (3,) that puts the CoM of the robot and its load (percepts
    ``comX``, ``comY``) above the middle of the feet; z: the model's CoM now.

    A CoM task servoes the CoM of every body of the model, resting objects included: its
    goal is shifted by their part, the model's CoM minus the loaded one.
    """
    com = run.model.com().copy()
    shift = com[:2] - np.array([percepts["comX"], percepts["comY"]])
    com[:2] = np.array([percepts["feetX"], percepts["feetY"]]) + shift
    return com


class Balance(Action):
    """Keep the CoM of the robot and its load (task ``com_task``, x y) above the middle of
    the feet (Table 4.3: the ZMP at the centre of the base of support, at rest)."""

    def update(self, t, interest, parameters, percepts):
        task = self.run.controller.task(self.option("com_task"))
        goal = task.goal(self.run.model, t).position
        target = com_goal_above_feet(self.run, percepts)
        if goal.size >= 2 and np.linalg.norm(goal[:2] - target[:2]) > 1e-4:
            task.set_target(target)


class GetUp(Action):
    """Control the CoM and the seat contacts to get up (Table 4.3, §3.1.1).

    The CoM (task ``com_task``) goes above the middle of the feet; once its projection is
    ``margin`` inside their polygon the seat contacts (``seat_contacts``) open. With
    ``height`` (the standing CoM's world height [m]; the task must control z) the CoM then
    rises to it along a minimum-jerk path of ``rise_time`` [s] (default 1 s).
    """

    provides = ("isUp",)

    def __init__(self, *args) -> None:
        super().__init__(*args)
        self.up = False
        self.height = self.options.get("height")
        if self.height is not None and "z" not in self.run.controller.task(
                self.option("com_task")).components:
            raise ConfigError(f"decision action {self.name!r}: option 'height' needs the CoM "
                              f"task {self.option('com_task')!r} to control z")

    def update(self, t, interest, parameters, percepts):
        if self.up or not self.ready(t, interest):
            return
        task = self.run.controller.task(self.option("com_task"))
        target = com_goal_above_feet(self.run, percepts)
        task.set_target(target)
        if percepts["dCoMinCH"] >= float(self.options.get("margin", 0.01)):
            self.switch(self.option("seat_contacts"), close=False)
            self.up = True
            self.note(t, "seat contacts opened")
            if self.height is not None:
                from wbc.scenarios.control import set_task_goal

                target[2] = float(self.height)
                set_task_goal(task, CoMTarget(position=target.tolist(),
                                              duration=float(self.options.get("rise_time", 1.0))),
                              self.run.model, t, self.run.posture)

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
            self.done(t)
            self.note(t, f"walk ended {'at' if self.arrived else 'short of'} its goal")
        if (self.ready(t, interest) and not self.walking_started and not self.arrived
                and walking.finished(t) and all(walking.on_ground.values())):
            self.goal = self.target(parameters, percepts)
            walking.goto(self.goal, t=t)
            self.walking_started = True
            self.note(t, f"walk to ({self.goal[0]:.3f}, {self.goal[1]:.3f})")

    def state(self):
        return {"isWalking": float(self.walking_started), "hasArrived": float(self.arrived)}


class Reposition(Walk):
    """Walk to a place by a frame (goal parameters ``toward``, ``distance``: the middle of
    the feet ``distance`` short of the frame), again each time it is elected anew.

    Percepts: isRepositioning (a walk under way), repositionsMade.
    """

    provides = ("isRepositioning", "repositionsMade")

    def __init__(self, *args) -> None:
        super().__init__(*args)
        self.completed = 0

    def update(self, t, interest, parameters, percepts):
        before = self.walking_started
        super().update(t, interest, parameters, percepts)
        if before and not self.walking_started:
            self.completed += 1
            self.arrived = False  # the next election walks again

    def state(self):
        return {"isRepositioning": float(self.walking_started),
                "repositionsMade": float(self.completed)}


class MakeStep(Walk):
    """One corrective step of ``length`` toward a frame (``toward``) or toward the critical
    border of the support polygon (``toward: critical``: from the middle of the feet to the
    CoM of the robot and its load), as one walk of the walking behaviour.

    Percepts: isStepping, stepCompletion (the walk's elapsed share), stepsMade, and
    stepAge, the time since the last step ended [s] (:data:`NEVER` before the first).
    """

    provides = ("isStepping", "stepCompletion", "stepsMade", "stepAge")

    def __init__(self, *args) -> None:
        super().__init__(*args)
        self.start_time = self.end_time = None
        self.completed = 0
        self.progress = 0.0
        self.last_end: float | None = None

    def target(self, parameters, percepts):
        feet = np.array([percepts["feetX"], percepts["feetY"]])
        length = float(parameters.get("length", self.options.get("length", 0.05)))
        toward = parameters.get("toward", "critical")
        if toward == "critical":  # the CoM (with the load) leans toward the border
            direction = np.array([percepts["comX"], percepts["comY"]]) - feet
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
            self.last_end = float(t)
            self.arrived = False  # another step may be needed later
        self.progress = 0.0
        if self.walking_started and self.end_time > self.start_time:
            self.progress = min(max((t - self.start_time) / (self.end_time - self.start_time),
                                    0.0), 1.0)

    def state(self):
        age = NEVER if self.last_end is None else self.run.world.t - self.last_end
        return {"isStepping": float(self.walking_started), "stepCompletion": self.progress,
                "stepsMade": float(self.completed), "stepAge": float(age)}
