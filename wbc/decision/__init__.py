"""High-level decision by fuzzy rules that set task weights (thesis chapter 4).

Percepts (raw and fuzzy values of the world) feed goals, whose desires elect actions;
each action weights its children tasks (Eqs. 4.1-4.2). Rules, thresholds and blending
factors are data from a config file.
"""

from wbc.decision.engine import ActionTasks, Decision, DecisionEngine, Goal
from wbc.decision.fuzzy import clamp, desire, fuzzy_and, fuzzy_not, fuzzy_or, lin
from wbc.decision.rules import FUNCTIONS, Rule, parse_rule

__all__ = [
    "FUNCTIONS",
    "ActionTasks",
    "Decision",
    "DecisionEngine",
    "Goal",
    "Rule",
    "clamp",
    "desire",
    "fuzzy_and",
    "fuzzy_not",
    "fuzzy_or",
    "lin",
    "parse_rule",
]
