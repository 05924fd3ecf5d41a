"""Pushing an object by its handle with the nearer hand: a door by its knob (§4.2.1.2).

A push reaches the handle with the hand nearest to it, holds the hand on it by closures
(in the controller and the simulator), and drives the hand's goal ``depth`` beyond the
handle along the handle frame's x axis (the direction the object gives way) until the
handle stops moving: the arm can push no further. The hand then lets go; a new push needs
the robot to have moved (repositioned) since.
"""

from __future__ import annotations

import numpy as np

from wbc.config import FrameTarget
from wbc.decision.actions import Action
from wbc.exceptions import ConfigError


class Push(Action):
    """Push the ``handle`` (a frame) with the nearer of ``hands`` (Table 4.3 extended).

    Options: ``hands``: {task: [closures]}, each hand's task (a position task of a hand
    frame) and the closures holding that frame on the handle; ``handle``: the handle's
    frame, x axis the pushing direction; ``reach`` [m] (default 5 mm): the closures close
    when the hand is that near; ``duration`` [s] (1.5): the approach's minimum-jerk time;
    ``depth`` [m] (0.05): how far beyond the handle the pushing hand's goal is held;
    ``stall_speed`` [m/s] (0.01) and ``stall_time`` [s] (0.5): the push ends once the
    handle has moved slower for that long; ``moved`` [m] (0.03): how far the feet must
    have gone since a push for the next one.

    Percepts: isPushing (a hand on the handle), hasPushed (a push ended and the feet have
    not moved since), pushesMade, dFeetHandle (horizontal distance from the middle of the
    feet, ``decision.feet``, to the handle [m]).
    """

    provides = ("isPushing", "hasPushed", "pushesMade", "dFeetHandle")

    def __init__(self, *args) -> None:
        super().__init__(*args)
        self.hands: dict[str, list[str]] = {task: list(names) for task, names
                                            in self.option("hands").items()}
        if not self.hands:
            raise ConfigError(f"decision action {self.name!r}: 'hands' names no hand")
        self.handle = self.option("handle")
        decision = self.run.config.decision
        self.feet = list(decision.feet) if decision is not None else []
        self.hand: str | None = None  # the task of the hand in use
        self.phase = "idle"  # idle → approach → pushing → idle
        self.pushes = 0
        self.pushed_from: np.ndarray | None = None  # mid-feet where the last push ended
        self._slow_since: float | None = None

    def _mid_feet(self) -> np.ndarray:
        model = self.run.model
        return np.mean([model.frame_position(f)[:2] for f in self.feet], axis=0)

    def _gap(self, task_name: str) -> float:
        model = self.run.model
        frame = self.run.controller.task(task_name).frame
        handle = model.frame_position(self.handle)
        return float(np.linalg.norm(model.frame_position(frame) - handle))

    def update(self, t, interest, parameters, percepts):
        from wbc.scenarios.control import set_task_goal

        model, controller = self.run.model, self.run.controller
        if self.pushed_from is not None and np.linalg.norm(
                self._mid_feet() - self.pushed_from) > float(self.options.get("moved", 0.03)):
            self.pushed_from = None
        if self.phase == "idle" and self.pushed_from is None and self.ready(t, interest):
            self.hand = min(self.hands, key=self._gap)
            self.phase = "approach"
            set_task_goal(controller.task(self.hand),
                          FrameTarget(frame=self.handle,
                                      duration=float(self.options.get("duration", 1.5))),
                          model, t, self.run.posture)
            self.note(t, f"{self.hand} reaches for {self.handle} "
                         f"({self._gap(self.hand) * 1e3:.0f} mm away)")
        for task_name in self.hands:  # the other hand is left to the posture
            if task_name != self.hand or self.phase == "idle":
                controller.task(task_name).weight = 0.0
        if self.phase == "approach":
            if interest <= 0.0:
                self.phase, self.hand = "idle", None
            elif self._gap(self.hand) <= float(self.options.get("reach", 0.005)):
                self.switch(self.hands[self.hand], close=True)
                self.phase, self._slow_since = "pushing", None
                self.note(t, f"{self.hand} holds {self.handle}")
        if self.phase == "pushing":
            handle = model.frame_placement(self.handle)
            depth = float(self.options.get("depth", 0.05))
            goal = handle.translation + depth * handle.rotation[:, 0]  # along the handle's x
            controller.task(self.hand).set_target(goal)
            speed = float(np.linalg.norm(model.frame_velocity(self.handle)[:3]))
            if speed >= float(self.options.get("stall_speed", 0.01)):
                self._slow_since = None
            elif self._slow_since is None:
                self._slow_since = t
            elif t - self._slow_since >= float(self.options.get("stall_time", 0.5)):
                self.switch(self.hands[self.hand], close=False)
                self.pushes += 1
                self.pushed_from = self._mid_feet()
                self.phase, self.hand = "idle", None
                self.done(t)
                self.note(t, f"push {self.pushes} ended: {self.handle} stopped")

    def state(self):
        handle = self.run.model.frame_position(self.handle)[:2]
        reach = float(np.linalg.norm(handle - self._mid_feet())) if self.feet else 10.0
        return {"isPushing": float(self.phase == "pushing"),
                "hasPushed": float(self.pushed_from is not None),
                "pushesMade": float(self.pushes), "dFeetHandle": reach}
