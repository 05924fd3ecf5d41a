"""The decision engine in a run: percepts → desires → interests → task weights, each step.

Before each control step: measure the raw percepts (:mod:`wbc.decision.percepts`), add
the mission's constants and the actions' states, evaluate the fuzzy percepts of the
rules file in their order, let the engine elect (Eq. 4.1) and weight the tasks
(Eq. 4.2), then let each action act on its elected goal's parameters. Every step's
interests and elections are kept for the log, the plots and ``metrics.json``.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from wbc.decision.actions import Action, MakeStep
from wbc.decision.kinds import KINDS
from wbc.decision.manipulation import Grab
from wbc.decision.config import RulesConfig, load_rules
from wbc.decision.engine import ActionTasks, Decision, DecisionEngine, Goal
from wbc.decision.percepts import RAW_PERCEPTS, RawPercepts
from wbc.decision.rules import parse_rule
from wbc.exceptions import ConfigError

if TYPE_CHECKING:
    from wbc.config import DecisionConfig
    from wbc.scenarios.experiment import Experiment

#: Kinds whose action moves the feet with the walking behaviour.
WALKING_KINDS = ("walk", "make_step", "reposition")


class DecisionRunner:
    """The engine of ``config.rules`` driving ``run`` (an :class:`~wbc.scenarios.Experiment`)."""

    def __init__(self, run: Experiment, config: DecisionConfig, base_dir: Path | None = None) -> None:
        path = Path(config.rules)
        if not path.is_absolute() and base_dir is not None:
            path = base_dir / path
        self.rules: RulesConfig = load_rules(path)
        self.run = run
        self.mission = dict(config.mission)
        self.raw = RawPercepts(run, chair=config.chair, box=config.box,
                               grasp=dict(config.grasp), feet=config.feet,
                               seat_points=config.seat_points)
        self.actions: dict[str, Action] = {
            name: KINDS[action.kind](name, action, run, self.rules.threshold)
            for name, action in self.rules.actions.items()}
        known = set(RAW_PERCEPTS) | set(self.mission)
        for action in self.actions.values():
            known |= set(type(action).provides)
        self.fuzzy = {}
        for name, text in self.rules.percepts.items():
            self.fuzzy[name] = parse_rule(text, f"{path}: percepts.{name}", known)
            known.add(name)
        goals = [Goal(g.name, g.action,
                      parse_rule(g.adequacy, f"{path}: goals.{g.name}.adequacy", known),
                      parse_rule(g.opportunity, f"{path}: goals.{g.name}.opportunity", known),
                      dict(g.parameters)) for g in self.rules.goals]
        self.engine = DecisionEngine(goals, [ActionTasks(n, a.tasks)
                                             for n, a in self.rules.actions.items()])
        tasks = run.controller.tasks
        walking_tasks = [t.name for t in run.walking.tasks] if run.walking is not None else []
        for task in self.engine.owner:
            if task not in tasks:
                raise ConfigError(f"{path}: actions: unknown task {task!r} (tasks: "
                                  f"{', '.join(tasks)})")
            if task in walking_tasks:
                raise ConfigError(f"{path}: actions: the walking task {task!r} is weighted by "
                                  f"the walking actions' option 'walking_weight', not as a task")
        self.walking_tasks = walking_tasks
        self.percepts: dict[str, float] = {}
        self.decision: Decision | None = None
        self.history: list[tuple[float, dict[str, float]]] = []
        self._steps_seen = 0

    def update(self, t: float) -> Decision:
        percepts = self.raw.measure()
        percepts.update(self.mission)
        for action in self.actions.values():
            percepts.update(action.state())
        for name, rule in self.fuzzy.items():
            percepts[name] = rule(percepts)
        decision = self.engine.think(percepts)
        controller = self.run.controller
        for task, weight in decision.weights.items():
            controller.task(task).weight = weight
        if self.walking_tasks:
            weight = max((float(self.actions[n].options.get("walking_weight", 1.0))
                          * decision.interests[n]
                          for n, a in self.actions.items() if a.kind in WALKING_KINDS), default=0.0)
            for task in self.walking_tasks:
                controller.task(task).weight = weight
        for name, action in self.actions.items():
            goal = decision.elected[name]
            parameters = self.engine.goal(goal).parameters if goal is not None else {}
            action.track(t, decision.interests[name])
            action.update(t, decision.interests[name], dict(parameters), percepts)
        steps = sum(a.completed for a in self.actions.values() if isinstance(a, MakeStep))
        if steps > self._steps_seen:  # a completed corrective step clears a grab problem
            self._steps_seen = steps
            for grab in self.actions.values():
                if isinstance(grab, Grab):
                    grab.clear_problem()
        self.percepts, self.decision = percepts, decision
        self.history.append((float(t), dict(decision.interests)))
        return decision

    def elected_actions(self) -> list[dict]:
        """When each action's interest first rose above the threshold, and its last value."""
        threshold, out = self.rules.threshold, []
        for name in self.actions:
            times = [t for t, interests in self.history if interests[name] >= threshold]
            out.append({"action": name, "first_elected": times[0] if times else None,
                        "peak_interest": max((i[name] for _, i in self.history), default=0.0),
                        "log": [{"t": t, "what": m} for t, m in self.actions[name].log]})
        return out
