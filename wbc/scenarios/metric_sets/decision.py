"""Chapter 4: which actions the decision engine elected, when, and what they did."""

from __future__ import annotations

from typing import TYPE_CHECKING

from wbc.exceptions import ConfigError
from wbc.scenarios.metric_sets import register

if TYPE_CHECKING:
    from wbc.scenarios.experiment import Experiment


@register
class DecisionMetrics:
    """``elected_actions``: per action the first time its interest reached the engine's
    threshold, its peak interest and its log; ``action_sequence``: the actions in the order
    they were first elected; ``final_percepts``: the percepts at the end."""

    name = "decision"
    names = ("elected_actions", "action_sequence", "peak_interests", "final_percepts")

    def __init__(self, run: Experiment) -> None:
        if run.decision is None:
            raise ConfigError("outputs.metrics: 'decision' needs a 'decision' section")

    def update(self, run: Experiment) -> None:
        pass

    def result(self, run: Experiment) -> dict:
        elected = run.decision.elected_actions()
        sequence = sorted((e for e in elected if e["first_elected"] is not None),
                          key=lambda e: e["first_elected"])
        return {
            "elected_actions": elected,
            "action_sequence": [e["action"] for e in sequence],
            "peak_interests": {e["action"]: e["peak_interest"] for e in elected},
            "final_percepts": {k: float(v) for k, v in run.decision.percepts.items()},
        }
