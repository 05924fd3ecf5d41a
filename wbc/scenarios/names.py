"""Check every name of a config against the robot model and the config itself.

Run before anything is built, so that a misspelt joint, frame, task, contact, object,
event or flag is reported with its key path — never as a traceback from a step.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable

from wbc.config import (
    ActivateAction,
    CloseAction,
    CoMTarget,
    CoMTaskConfig,
    ContactForceTaskConfig,
    ContactForceTrigger,
    DeactivateAction,
    DistanceTrigger,
    ExperimentConfig,
    FlagAction,
    FlagTrigger,
    FrameTarget,
    FrameTaskConfig,
    GoalAction,
    JointTaskConfig,
    LevelAction,
    OpenAction,
    SupportTrigger,
    TaskErrorTrigger,
    TorqueTaskConfig,
    WalkAction,
    WeightAction,
)
from wbc.exceptions import ConfigError
from wbc.model import RobotModel
from wbc.scenarios.metric_sets import metric_names
from wbc.solvers import available_backends

WORLD = "universe"


def walking_task_names(config: ExperimentConfig) -> list[str]:
    """Names of the tasks the walking behaviour adds (``walk_com``, ``walk_<sole>``)."""
    if config.walking is None:
        return []
    return ["walk_com", *(f"walk_{sole}" for sole in config.walking.soles.values())]


class _Checker:
    def __init__(self, config: ExperimentConfig, model: RobotModel) -> None:
        self.config, self.model = config, model
        self.errors: list[str] = []
        self.frames = set(model.frame_names) | {WORLD}
        self.joints = set(model.joint_names)
        self.objects = {obj.name for obj in config.environment.objects}
        self.tasks = [t.name for t in config.tasks] + walking_task_names(config)
        self.controller_contacts = [n for c in config.controller.contacts for n in c.frames] + [
            c.name for c in config.controller.closures]
        self.sim_contacts = [n for c in config.simulation.contacts for n in c.contact_names()]
        self.sim_interactions = self.sim_contacts + [c.name for c in config.simulation.closures]

    def need(self, key: str, kind: str, names: Iterable[str], valid: Iterable[str]) -> None:
        valid = sorted(set(valid))
        for name in names:
            if name not in valid:
                close = difflib.get_close_matches(name, valid, n=3)
                hint = f"; did you mean {', '.join(map(repr, close))}?" if close else (
                    f"; valid: {', '.join(valid[:12])}{' …' if len(valid) > 12 else ''}" if valid
                    else f"; there is no {kind}")
                self.errors.append(f"{key}: unknown {kind} {name!r}{hint}")

    def run(self) -> list[str]:
        config = self.config
        one_dof = [j for j in self.model.joint_names if self.model.v_slice(j).stop
                   - self.model.v_slice(j).start == 1]
        self.need("robot.joints", "joint", config.robot.joints, one_dof)
        self.need("robot.on_floor", "frame", config.robot.on_floor, self.frames)
        for i, group in enumerate(config.simulation.contacts):
            self.need(f"simulation.contacts[{i}].frames", "frame", group.frames, self.frames)
            self.need(f"simulation.contacts[{i}].against", "floor or object", [group.against],
                      [*self.objects, *(["floor"] if config.environment.floor else [])])
        for i, closure in enumerate(config.simulation.closures):
            self.need(f"simulation.closures[{i}]", "frame", [closure.frame, closure.other_frame],
                      self.frames)
        self._controller()
        self._tasks()
        self._walking()
        self._events()
        self._decision()
        self.need("outputs.frames", "frame", config.outputs.frames, self.frames)
        from wbc.plots import PLOTS

        self.need("outputs.plots", "plot kind", config.outputs.plots or [], PLOTS)
        sets = metric_names()
        self.need("outputs.metrics", "metric set", config.outputs.metrics, set(sets) - {"base"})
        known = {m for s in config.outputs.metrics for m in sets.get(s, ())} | set(sets["base"])
        self.need("expect", "metric of the chosen metric sets", config.expect, known)
        return self.errors

    def _controller(self) -> None:
        controller = self.config.controller
        self.need("controller.backend", "installed QP backend", [controller.backend],
                  available_backends())
        for i, group in enumerate(controller.contacts):
            self.need(f"controller.contacts[{i}].frames", "frame", group.frames, self.frames)
        for i, closure in enumerate(controller.closures):
            self.need(f"controller.closures[{i}]", "frame", [closure.frame, closure.other_frame],
                      self.frames)
        for i, avoidance in enumerate(controller.avoidance):
            self.need(f"controller.avoidance[{i}].frame", "frame", [avoidance.frame], self.frames)
            self.need(f"controller.avoidance[{i}].obstacle", "object", [avoidance.obstacle],
                      self.objects)
        self.need("controller.position_limits", "joint", controller.position_limits,
                  self.model.actuated_joint_names)

    def _tasks(self) -> None:
        actuated = self.model.actuated_joint_names
        for i, task in enumerate(self.config.tasks):
            key = f"tasks[{i}]"
            if isinstance(task, JointTaskConfig | TorqueTaskConfig):
                self.need(f"{key}.joints", "actuated joint", task.joints or [], actuated)
                allowed = task.joints if task.joints is not None else actuated
                self.need(f"{key}.target", "joint of the task", task.target, allowed)
            elif isinstance(task, FrameTaskConfig):
                self.need(f"{key}.frame", "frame", [task.frame], self.frames)
                if task.target is not None and task.target.frame is not None:
                    self.need(f"{key}.target.frame", "frame", [task.target.frame], self.frames)
            elif isinstance(task, CoMTaskConfig) and task.target is not None:
                self.need(f"{key}.target.above", "frame", task.target.above or [], self.frames)
            elif isinstance(task, ContactForceTaskConfig):
                self.need(f"{key}.contact", "controller contact or closure", [task.contact],
                          self.controller_contacts)
        repeated = sorted({n for n in self.tasks if self.tasks.count(n) > 1})
        if repeated:
            self.errors.append(f"tasks: names used twice (walking adds walk_com and walk_<sole>): "
                               f"{repeated}")

    def _walking(self) -> None:
        walking = self.config.walking
        if walking is None:
            return
        self.need("walking.soles", "frame", walking.soles.values(), self.frames)
        for foot, names in walking.sole_contacts.items():
            self.need(f"walking.sole_contacts.{foot}", "controller contact", names,
                      self.controller_contacts)

    def _decision(self) -> None:
        decision = self.config.decision
        if decision is None:
            return
        for key in ("chair", "box"):
            name = getattr(decision, key)
            if name is not None:
                self.need(f"decision.{key}", "object", [name], self.objects)
        self.need("decision.grasp", "frame", [*decision.grasp, *decision.grasp.values()],
                  self.frames)
        self.need("decision.feet", "frame", decision.feet, self.frames)
        self.need("decision.seat_points", "frame", decision.seat_points, self.frames)

    def _events(self) -> None:
        events = self.config.events
        names = [e.name for e in events]
        flags_set = {a.set_flag for e in events for a in e.do if isinstance(a, FlagAction)}
        tasks = {t.name: t for t in self.config.tasks}
        for i, event in enumerate(events):
            key = f"events[{i}]"
            if event.after is not None:
                self.need(f"{key}.after", "event", [event.after], [n for n in names if n != event.name])
            when = event.when
            if isinstance(when, FlagTrigger):
                self.need(f"{key}.when.flag", "flag set by an event", [when.flag], flags_set)
            elif isinstance(when, SupportTrigger):
                self.need(f"{key}.when.com_inside", "frame", when.com_inside, self.frames)
            elif isinstance(when, TaskErrorTrigger):
                self.need(f"{key}.when.task_error", "task", [when.task_error], self.tasks)
            elif isinstance(when, ContactForceTrigger):
                self.need(f"{key}.when.contact_force", "simulator contact", when.contact_force,
                          self.sim_contacts)
            elif isinstance(when, DistanceTrigger):
                self.need(f"{key}.when.distance", "frame", when.distance, self.frames)
            for j, action in enumerate(event.do):
                self._action(f"{key}.do[{j}]", action, tasks)

    def _action(self, key: str, action, tasks) -> None:
        if isinstance(action, WeightAction | ActivateAction | DeactivateAction | GoalAction
                      | LevelAction):
            task = {WeightAction: "weight", ActivateAction: "activate",
                    DeactivateAction: "deactivate", GoalAction: "goal",
                    LevelAction: "level"}[type(action)]
            self.need(f"{key}.{task}", "task", [getattr(action, task)], self.tasks)
            if isinstance(action, GoalAction) and action.goal in tasks:
                self._goal(key, tasks[action.goal], action.target)
        elif isinstance(action, OpenAction | CloseAction):
            names = action.open if isinstance(action, OpenAction) else action.close
            verb = "open" if isinstance(action, OpenAction) else "close"
            if action.where in ("controller", "both"):
                self.need(f"{key}.{verb}", "controller contact or closure", names,
                          self.controller_contacts)
            if action.where in ("simulator", "both"):
                self.need(f"{key}.{verb}", "simulator contact or closure", names,
                          self.sim_interactions)
        elif isinstance(action, WalkAction) and self.config.walking is None:
            self.errors.append(f"{key}.walk: the experiment has no 'walking' section")

    def _goal(self, key: str, task, target: dict) -> None:
        from pydantic import ValidationError

        try:
            if isinstance(task, FrameTaskConfig):
                parsed = FrameTarget.model_validate(target)
                self.need(f"{key}.target.frame", "frame", [parsed.frame] if parsed.frame else [],
                          self.frames)
            elif isinstance(task, CoMTaskConfig):
                parsed = CoMTarget.model_validate(target)
                self.need(f"{key}.target.above", "frame", parsed.above or [], self.frames)
            elif isinstance(task, JointTaskConfig):
                joints = task.joints if task.joints is not None else self.model.actuated_joint_names
                self.need(f"{key}.target", "joint of the task", target, joints)
                bad = [k for k, v in target.items() if not isinstance(v, int | float)]
                if bad:
                    self.errors.append(f"{key}.target: joint targets must be numbers: {bad}")
            else:
                self.errors.append(f"{key}.goal: task {task.name!r} ({task.type}) takes no goal")
        except ValidationError as error:
            first = error.errors(include_url=False)[0]
            where = ".".join(str(p) for p in first["loc"])
            self.errors.append(f"{key}.target.{where}: {first['msg']}")


def check_names(config: ExperimentConfig, model: RobotModel, source: str = "<config>") -> None:
    """Raise :class:`ConfigError` listing every unknown name of ``config`` with its key."""
    errors = _Checker(config, model).run()
    if errors:
        raise ConfigError(f"invalid experiment config:\n  " + "\n  ".join(
            f"{source}: {e}" for e in errors))
