"""The iCub's manipulation actions (thesis Table 4.3, §4.2): grab, lift, carry, release.

A grasp is a set of closures (hand frames held on box frames) switched in the controller
and the simulator; the actions expose ``hasGrabbed``, ``ProblemGrab``, ``hasLifted``,
``hasCarried``, ``isPlaced`` and ``hasReleased`` as percepts. Lift, carry and release
act again once their interest has fallen to zero and risen: a dropped box is grabbed,
lifted and carried anew.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from wbc.config import FrameTarget
from wbc.decision.actions import Action
from wbc.exceptions import ConfigError
from wbc.tasks import MinimumJerkPose


class Grab(Action):
    """Hands to their box frames (options ``hands``: {task: box frame}); the closures
    (``closures``) close once every hand frame is within ``reach`` [m] (default 5 mm) of
    its box frame.

    With ``duration`` [s] the hands go along minimum-jerk paths of that duration, planned
    when the grab starts and again when a box frame has moved ``replan`` [m] (default 1 cm)
    from the planned goal; without it the goals are set-points on the box frames, renewed
    each step. ProblemGrab rises when the hands stop approaching (|ḋ| below ``stall_rate``
    [m/s] for ``stall_time`` [s]) while the interest is above the threshold. hasGrabbed
    falls again when another action (a release) opens the closures.
    """

    provides = ("hasGrabbed", "ProblemGrab")

    def __init__(self, *args) -> None:
        super().__init__(*args)
        self.grabbed = False
        self.problem = False
        self._stalled_since: float | None = None
        self._planned: dict[str, np.ndarray] = {}

    def _closed(self) -> bool:
        controller, scene = self.run.controller, self.run.scene
        for name in self.option("closures"):
            if name in controller.contacts and not controller.contact(name).closed:
                return False
            interaction = scene.interaction(name)
            if interaction is not None and not interaction.is_enabled():
                return False
        return True

    def update(self, t, interest, parameters, percepts):
        if self.grabbed and not self._closed():
            self.grabbed = False
            self.note(t, "closures opened: the box is no longer held")
        if self.grabbed or interest <= 0.0:
            self._stalled_since = None
            self._planned.clear()
            return
        from wbc.scenarios.control import set_task_goal

        hands = self.option("hands")
        model, controller = self.run.model, self.run.controller
        duration = self.options.get("duration")
        replan = float(self.options.get("replan", 0.01))
        for task_name, frame in hands.items():
            goal = model.frame_position(frame)
            planned = self._planned.get(task_name)
            if duration is None or planned is None or np.linalg.norm(goal - planned) > replan:
                set_task_goal(controller.task(task_name),
                              FrameTarget(frame=frame, duration=duration), model, t,
                              self.run.posture)
                self._planned[task_name] = goal.copy()
        reach = float(self.options.get("reach", 0.005))
        gaps = [float(np.linalg.norm(model.frame_position(controller.task(n).frame)
                                     - model.frame_position(f))) for n, f in hands.items()]
        if max(gaps) <= reach:
            self.switch(self.option("closures"), close=True)
            self.grabbed, self.problem = True, False
            self._planned.clear()
            self.note(t, f"closures closed (hands within {max(gaps) * 1e3:.1f} mm)")
            return
        rate, stall = percepts["dHandBoxRate"], float(self.options.get("stall_rate", 0.002))
        if interest >= self.threshold and abs(rate) < stall:
            self._stalled_since = t if self._stalled_since is None else self._stalled_since
            stall_time = float(self.options.get("stall_time", 0.5))
            if not self.problem and t - self._stalled_since >= stall_time:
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
    """Raise the hands' goals by ``height`` [m] over ``duration`` [s] (options ``hands``:
    tasks), or move them by the goal's ``offset`` [m] (3,); again once its interest has
    fallen to zero and risen (the box dropped and grabbed anew)."""

    provides = ("hasLifted",)

    def __init__(self, *args) -> None:
        super().__init__(*args)
        self.lifted = False
        self.end = math.inf

    def update(self, t, interest, parameters, percepts):
        if interest <= 0.0:
            self.lifted, self.end = False, math.inf
        if self.lifted or not self.ready(t, interest):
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


class Legs:
    """Minimum-jerk legs one after the other: a trajectory t -> TrajectoryPoint."""

    def __init__(self, legs: list[MinimumJerkPose]) -> None:
        self.legs = legs
        self.end_time = legs[-1].t_start + legs[-1].duration

    def __call__(self, t: float):
        for leg in self.legs[:-1]:
            if t < leg.t_start + leg.duration:
                return leg(t)
        return self.legs[-1](t)


class Carry(Action):
    """Carry the held box to ``target`` and set it down there (the move of §4.2.3).

    The box's frame (option ``box``, default the decision's box) rises by ``clearance``
    [m] (default 5 cm), moves over the ``target`` [m] (world position of that frame; the
    goal's parameter, else the option) and comes down onto it, three minimum-jerk legs of
    ``durations`` [s] (default 1, 2, 1 s). The hands' goals (options ``hands``: tasks)
    keep the pose they have on the box when the carry starts. hasCarried: the path is
    over; isPlaced: the box's frame is within ``tolerance`` [m] (default 2 cm) of the
    target, whoever holds it.
    """

    provides = ("hasCarried", "isPlaced")

    def __init__(self, *args) -> None:
        super().__init__(*args)
        decision = self.run.config.decision
        self.box = self.options.get("box", decision.box if decision is not None else None)
        if self.box is None:
            raise ConfigError(f"decision action {self.name!r} needs option 'box' (a frame)")
        self.target = (np.array(self.options["target"], dtype=float)
                       if "target" in self.options else None)
        self.durations = [float(d) for d in self.options.get("durations", (1.0, 2.0, 1.0))]
        if len(self.durations) != 3 or min(self.durations) <= 0.0:
            raise ConfigError(f"decision action {self.name!r}: 'durations' must be three "
                              f"positive times [s], got {self.durations}")
        self.path_end = math.inf

    def update(self, t, interest, parameters, percepts):
        if "target" in parameters:
            self.target = np.array(parameters["target"], dtype=float)
        if interest <= 0.0:
            self.path_end = math.inf
            return
        if math.isfinite(self.path_end) or not self.ready(t, interest):
            return
        if self.target is None or self.target.shape != (3,):
            raise ConfigError(f"decision action {self.name!r} needs a 'target' [x, y, z] [m]")
        model, controller = self.run.model, self.run.controller
        box = model.frame_placement(self.box)
        lift = np.array([0.0, 0.0, float(self.options.get("clearance", 0.05))])
        stops = [box.translation + lift, self.target + lift, self.target]
        for task_name in self.option("hands"):
            task = controller.task(task_name)
            hand_on_box = box.actInv(model.frame_placement(task.frame))
            poses = [model.frame_placement(task.frame)]
            poses += [pin.SE3(box.rotation, stop) * hand_on_box for stop in stops]
            legs, start = [], t
            for begin, end, duration in zip(poses[:-1], poses[1:], self.durations):
                legs.append(MinimumJerkPose(begin, end, duration, start))
                start += duration
            task.set_trajectory(Legs(legs))
        self.path_end = t + sum(self.durations)
        self.note(t, f"carry to ({', '.join(f'{x:.3f}' for x in self.target)}) in "
                     f"{sum(self.durations):g} s")

    def state(self):
        placed = 0.0
        if self.target is not None:
            error = np.linalg.norm(self.run.model.frame_position(self.box) - self.target)
            placed = float(error <= float(self.options.get("tolerance", 0.02)))
        return {"hasCarried": float(self.run.world.t >= self.path_end), "isPlaced": placed}


class Release(Action):
    """Open the closures (``closures``): drop or put down; again once its interest has
    fallen to zero and risen."""

    provides = ("hasReleased",)

    def __init__(self, *args) -> None:
        super().__init__(*args)
        self.released = False

    def update(self, t, interest, parameters, percepts):
        if interest <= 0.0:
            self.released = False
        if self.released or not self.ready(t, interest):
            return
        self.switch(self.option("closures"), close=False)
        self.released = True
        self.note(t, "closures opened")

    def state(self):
        return {"hasReleased": float(self.released)}
