"""The decision engine: goals elect actions, actions weight their tasks (thesis §4.1.2).

A **goal** G_k drives one action with a desire δ_{j,k} = α_{j,k} · θ_{j,k}, its
adequacy ("I want") times its opportunity ("I can"), both fuzzy rules on the percepts.
Per action the goal of largest desire is elected, δ*_j = max_k δ_{j,k} (Eq. 4.1), and
its parameters go to the action. An **action** A_j has children tasks with constant
blending factors β_{i,j} (each task has one parent action); their weights are
ω_i = β_{i,j} δ*_j (Eq. 4.2). Weights thus change as continuously as the percepts: no
transition task is needed. The engine is generic: rules, percepts and actions are data.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from wbc.decision.fuzzy import desire
from wbc.decision.rules import Percepts, Rule
from wbc.exceptions import ConfigError


@dataclass(frozen=True)
class Goal:
    """A need of the mission: drives ``action`` with parameters, when wanted and possible."""

    name: str
    action: str
    adequacy: Rule
    opportunity: Rule
    parameters: Mapping[str, Any] = field(default_factory=dict)

    def desire(self, percepts: Percepts) -> float:
        """δ = α · θ (§4.1.2)."""
        return desire(self.adequacy(percepts), self.opportunity(percepts))


@dataclass(frozen=True)
class ActionTasks:
    """An action's children: {task: β} (constant blending factors)."""

    name: str
    blending: Mapping[str, float]


@dataclass
class Decision:
    """One think: every goal's desire, each action's interest δ* and elected goal, ω of tasks."""

    desires: dict[str, float]
    interests: dict[str, float]
    elected: dict[str, str | None]
    weights: dict[str, float]


class DecisionEngine:
    """Elect per action its most desired goal (Eq. 4.1) and weight the tasks (Eq. 4.2).

    Args:
        goals: the mission's goals (each names one action).
        actions: the actions and their tasks' blending factors; a task belongs to one action.
    """

    def __init__(self, goals: Sequence[Goal], actions: Sequence[ActionTasks]) -> None:
        self.actions = {a.name: a for a in actions}
        if len(self.actions) != len(actions):
            raise ConfigError("decision: action names must be unique")
        owner: dict[str, str] = {}
        for action in actions:
            for task, beta in action.blending.items():
                if task in owner:
                    raise ConfigError(f"decision: task {task!r} has two parent actions, "
                                      f"{owner[task]!r} and {action.name!r}")
                if not 0.0 <= float(beta):
                    raise ConfigError(f"decision: β of task {task!r} in {action.name!r} must be ≥ 0")
                owner[task] = action.name
        self.owner = owner
        self.goals = list(goals)
        names = [g.name for g in self.goals]
        if len(set(names)) != len(names):
            raise ConfigError("decision: goal names must be unique")
        for goal in self.goals:
            if goal.action not in self.actions:
                raise ConfigError(f"decision: goal {goal.name!r} drives unknown action "
                                  f"{goal.action!r} (actions: {', '.join(self.actions)})")

    def think(self, percepts: Percepts) -> Decision:
        desires = {goal.name: goal.desire(percepts) for goal in self.goals}
        interests = dict.fromkeys(self.actions, 0.0)
        elected: dict[str, str | None] = dict.fromkeys(self.actions)
        for goal in self.goals:  # Eq. 4.1; the first goal listed wins a tie
            if desires[goal.name] > interests[goal.action] or (
                    elected[goal.action] is None and desires[goal.name] > 0.0):
                interests[goal.action] = desires[goal.name]
                elected[goal.action] = goal.name
        weights = {task: float(beta) * interests[action.name]  # Eq. 4.2
                   for action in self.actions.values() for task, beta in action.blending.items()}
        return Decision(desires, interests, elected, weights)

    def goal(self, name: str) -> Goal:
        return next(g for g in self.goals if g.name == name)
