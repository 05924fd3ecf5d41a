"""Fuzzy operators, LIN (§4.1.4.3), rules as text, and the election of Eqs. 4.1-4.2."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from wbc.decision import (
    ActionTasks,
    DecisionEngine,
    Goal,
    fuzzy_and,
    fuzzy_not,
    fuzzy_or,
    lin,
    parse_rule,
)
from wbc.exceptions import ConfigError

unit = st.floats(0.0, 1.0)


@given(unit, unit)
def test_operators_are_zadeh_s_and_de_morgan_holds(a, b):
    assert fuzzy_not(a) == pytest.approx(1.0 - a)
    assert fuzzy_and(a, b) == min(a, b) and fuzzy_or(a, b) == max(a, b)
    assert fuzzy_not(fuzzy_and(a, b)) == pytest.approx(fuzzy_or(fuzzy_not(a), fuzzy_not(b)))
    assert fuzzy_and(a, 1.0) == a and fuzzy_or(a, 0.0) == a


def test_lin_is_the_ramp_of_the_thesis():
    assert lin(0.75, 0.5, 1.0) == 0.0 and lin(0.75, 0.75, 1.0) == 0.0
    assert lin(0.75, 0.875, 1.0) == pytest.approx(0.5)
    assert lin(0.75, 1.2, 1.0) == 1.0
    assert lin(0.4, 0.1, 0.2) == 1.0 and lin(0.4, 0.3, 0.2) == pytest.approx(0.5)  # decreasing
    with pytest.raises(ConfigError, match="v0"):
        lin(1.0, 0.5, 1.0)


def test_rules_parse_with_precedence_and_functions():
    percepts = {"GetBox": 1.0, "hasGrabbed": 0.0, "ProblemGrab": 1.0, "isStepping": 0.8,
                "stepCompletion": 0.875, "dHandBox": 0.3}
    rule = parse_rule("GetBox AND NOT (hasGrabbed OR (ProblemGrab AND isStepping AND "
                      "LIN(0.75, stepCompletion, 1)))")
    # NOT(max(0, min(1, 0.8, 0.5))) = 0.5
    assert rule(percepts) == pytest.approx(0.5)
    assert rule.names == {"GetBox", "hasGrabbed", "ProblemGrab", "isStepping", "stepCompletion"}
    assert parse_rule("NOT GetBox OR hasGrabbed")(percepts) == 0.0  # NOT binds tightest
    assert parse_rule("hasGrabbed OR GetBox AND isStepping")(percepts) == pytest.approx(0.8)
    assert parse_rule("ABOVE(dHandBox, 0.2) AND BELOW(dHandBox, 0.5)")(percepts) == 1.0
    assert parse_rule("1")(percepts) == 1.0 and parse_rule("0.25")(percepts) == 0.25


@pytest.mark.parametrize("text, message", [
    ("GetBox AND", "unexpected end"),
    ("GetBox AND AND isNear", "unexpected 'AND'"),
    ("(GetBox", "expected ')'"),
    ("LIN(0, x)", "LIN takes 3 arguments"),
    ("GetBox ; isNear", "unexpected character ';'"),
    ("", "empty rule"),
])
def test_malformed_rules_name_the_rule_and_column(text, message):
    with pytest.raises(ConfigError, match="goals.grab.adequacy") as error:
        parse_rule(text, "goals.grab.adequacy")
    assert message in str(error.value)


def test_unknown_percepts_are_reported_with_the_valid_ones():
    with pytest.raises(ConfigError, match="unknown percept 'isNaer'.*isNear"):
        parse_rule("GetBox AND isNaer", "goals.grab.opportunity", known=["GetBox", "isNear"])


def _engine():
    near = parse_rule("isNear")
    return DecisionEngine(
        [Goal("grab_yellow", "grab", parse_rule("wantYellow"), near, {"box": "yellow"}),
         Goal("grab_blue", "grab", parse_rule("wantBlue"), near, {"box": "blue"}),
         Goal("walk_to_box", "walk", parse_rule("1"), parse_rule("NOT isNear"))],
        [ActionTasks("grab", {"left_hand": 1.0, "right_hand": 0.5}),
         ActionTasks("walk", {"walk_com": 1.0, "posture": 1e-2})])


def test_each_action_elects_its_most_desired_goal_and_weights_its_tasks():
    decision = _engine().think({"wantYellow": 0.9, "wantBlue": 0.4, "isNear": 0.5})
    assert decision.desires == pytest.approx({"grab_yellow": 0.45, "grab_blue": 0.2,
                                              "walk_to_box": 0.5})
    assert decision.elected == {"grab": "grab_yellow", "walk": "walk_to_box"}  # Eq. 4.1
    assert decision.interests == pytest.approx({"grab": 0.45, "walk": 0.5})
    assert decision.weights == pytest.approx({"left_hand": 0.45, "right_hand": 0.225,  # Eq. 4.2
                                              "walk_com": 0.5, "posture": 5e-3})


@given(st.floats(0.0, 1.0), st.floats(0.0, 1.0), st.floats(0.0, 1.0))
def test_weights_move_continuously_with_the_percepts(yellow, blue, near):
    engine, h = _engine(), 1e-4
    low = engine.think({"wantYellow": yellow, "wantBlue": blue, "isNear": max(near - h, 0.0)})
    high = engine.think({"wantYellow": yellow, "wantBlue": blue, "isNear": min(near + h, 1.0)})
    for task in low.weights:
        assert abs(high.weights[task] - low.weights[task]) <= 2 * h + 1e-12


def test_a_task_with_two_parents_or_a_goal_without_action_is_refused():
    rule = parse_rule("1")
    with pytest.raises(ConfigError, match="two parent actions"):
        DecisionEngine([], [ActionTasks("a", {"t": 1.0}), ActionTasks("b", {"t": 1.0})])
    with pytest.raises(ConfigError, match="unknown action 'fly'"):
        DecisionEngine([Goal("g", "fly", rule, rule)], [ActionTasks("a", {"t": 1.0})])
