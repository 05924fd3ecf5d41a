"""The decision engine's experiments (thesis §4.2) through ``wbc run``: rules elect the actions.

- ``decision_grab_near`` / ``decision_grab_far`` (§4.2.1.1, Figs. 4.4-4.5): seated, mission
  GetBox; near: get up and grab, no walk; far (the box 1 m ahead): get up, walk, grab, lift.
- ``decision_door`` (§4.2.1.2, Figs. 4.6-4.7): push the door by its knob as far as the arm
  goes, walk to the knob again, push with the nearer hand; three pushes.
- ``decision_uncertainty`` (§4.2.2, Figs. 4.8-4.9): the rules' reach is too long; the hands
  stop short, ProblemGrab rises, Correct Position steps toward the box, the box is grabbed.
- ``decision_move_light`` / ``decision_move_heavy`` (§4.2.3, Figs. 4.10-4.12): a box moved
  across the table; 0.1 kg needs nothing more, 2.5 kg fails the equilibrium test: the box
  is dropped, a step is made toward the critical direction, the box is put in place.
- Other boxes (three places, three masses) still complete the mission GetBox.

No config has events: the sequences come from the rules files (``configs/decision/``).
"""

from __future__ import annotations

import h5py
import numpy as np
import pytest

from tests.experiments.runs import log_file, passed_metrics
from tests.plots.conftest import assert_drawn
from tests.scenarios.conftest import CONFIGS, run_bundled
from wbc.config import load_config
from wbc.plots import DPI

NEAR, FAR, DOOR = "decision_grab_near", "decision_grab_far", "decision_door"
UNCERTAIN, LIGHT, HEAVY = "decision_uncertainty", "decision_move_light", "decision_move_heavy"
RUNS = (NEAR, FAR, DOOR, UNCERTAIN, LIGHT, HEAVY)
THRESHOLD = 0.5  # the rules files' election threshold
LIFT = 0.1  # the lift's rise [m]
DT = 0.01  # the configs' time step [s]
PERSIST = 0.45  # how long the heavy box's imbalance lasts before the drop and the step [s]


def _notes(metrics: dict, action: str) -> list[tuple[float, str]]:
    """What ``action`` logged: (time [s], message)."""
    entry = next(e for e in metrics["elected_actions"] if e["action"] == action)
    return [(item["t"], item["what"]) for item in entry["log"]]


def _when(metrics: dict, action: str, text: str, index: int = 0) -> float:
    times = [t for t, what in _notes(metrics, action) if text in what]
    assert len(times) > index, f"{action} never logged {text!r}: {_notes(metrics, action)}"
    return times[index]


def _series(log: h5py.File, name: str) -> np.ndarray:
    return log[f"decision/percepts/{name}"][:]


def _decision_times(log: h5py.File) -> np.ndarray:
    """When the engine used each row's percepts and interests [s]: a row is written after
    the step that followed the decision, dt later."""
    return log["timeline"][:] - DT


@pytest.mark.parametrize("name", RUNS)
def test_no_config_orders_the_actions_only_the_rules_elect_them(name):
    config = load_config(CONFIGS[name])
    assert config.events == [] and (config.walking is None or config.walking.goal is None)
    assert config.decision is not None and config.decision.rules.startswith("decision/")


def test_a_near_box_is_grabbed_after_getting_up_without_walking():
    metrics = passed_metrics(NEAR)
    up = _when(metrics, "get_up", "seat contacts opened")
    grabbed = _when(metrics, "grab", "closures closed")
    lifted = _when(metrics, "lift", "lift by")
    assert up < grabbed < lifted < 3.0
    assert metrics["peak_interests"]["walk"] < THRESHOLD  # never elected
    assert "walk" not in metrics["action_sequence"]
    assert metrics["box_rise"] == pytest.approx(LIFT, abs=0.01)
    with log_file(NEAR) as log:  # seated, then standing: the percepts that elect get_up and grab
        sitting = _series(log, "isSitting")
        assert sitting[1] == 1.0 and sitting[-1] == 0.0
        assert _series(log, "isNear")[1] == 0.0 and _series(log, "isNear")[-1] == 1.0


def test_a_far_box_needs_a_walk_between_getting_up_and_grabbing():
    metrics = passed_metrics(FAR)
    up = _when(metrics, "get_up", "seat contacts opened")
    start = _when(metrics, "walk", "walk to")
    end = _when(metrics, "walk", "walk ended at its goal")
    grabbed = _when(metrics, "grab", "closures closed")
    assert up < start < grabbed and _when(metrics, "lift", "lift by") > grabbed
    with log_file(FAR) as log:
        time = _decision_times(log)
        walk = log["decision/walk/interest"][:]
        during = (time >= start + 0.01) & (time <= end)
        assert walk[during].min() >= THRESHOLD  # the walk's interest holds while walking
        feet = _series(log, "feetX")
    assert feet[-1] - feet[1] < -0.5  # walked 0.5 m or more toward the box (−x)
    assert metrics["box_rise"] == pytest.approx(LIFT, abs=0.01)


def test_the_door_opens_past_twice_its_first_push_in_three_pushes_of_the_nearer_hand():
    metrics = passed_metrics(DOOR)
    angles = np.abs(metrics["push_angles"])
    assert len(angles) == 3
    assert angles[0] > np.radians(20.0)  # the first push goes as far as the arm does
    assert angles[2] >= 2.0 * angles[0] and np.all(np.diff(angles) > np.radians(20.0))
    reaches = [what for _, what in _notes(metrics, "push") if "reaches for" in what]
    assert [r.split()[0] for r in reaches] == ["push_l_hand", "push_l_hand", "push_r_hand"]
    for k in range(2):  # each push is followed by a walk to the knob, then the next push
        ended = _when(metrics, "push", f"push {k + 1} ended")
        walked = _when(metrics, "reposition", "walk to", k)
        arrived = _when(metrics, "reposition", "walk ended", k)
        assert ended < walked < arrived < _when(metrics, "push", "reaches for", k + 1)
    assert metrics["com_margin_min"] > 0.0


def test_a_reach_too_long_is_corrected_by_one_step_toward_the_box():
    metrics = passed_metrics(UNCERTAIN)
    problem = _when(metrics, "grab", "no progress")
    stepped = _when(metrics, "make_step", "walk to")
    arrived = _when(metrics, "make_step", "walk ended")
    grabbed = _when(metrics, "grab", "closures closed")
    assert problem <= stepped <= problem + 0.05  # Correct Position elected at once
    assert stepped < grabbed and _when(metrics, "lift", "lift by") > grabbed
    assert metrics["steps_made"] == 1 and metrics["peak_interests"]["walk"] < THRESHOLD
    with log_file(UNCERTAIN) as log:
        time = _decision_times(log)
        stalled = (time > problem - 0.5) & (time <= problem)
        # the hands stopped short of the box: ≈ 0 m/s, more than the closing 5 mm away (Fig. 4.9)
        assert np.abs(_series(log, "dHandBoxRate")[stalled]).max() < 0.002
        assert _series(log, "dHandBox")[stalled].min() > 0.005
        # the grab resumes once the step is three quarters done
        grab = log["decision/grab/interest"][:]
        completion = _series(log, "stepCompletion")
        stepping = (time > stepped + 0.01) & (time < arrived)
        assert grab[stepping & (completion < 0.75)].max() == 0.0
        assert grab[stepping & (completion > 0.9)].min() > 0.0
    assert metrics["box_rise"] == pytest.approx(LIFT, abs=0.01)


def test_a_light_box_is_moved_across_the_table_without_corrective_action():
    metrics = passed_metrics(LIGHT)
    assert metrics["steps_made"] == 0 and "make_step" not in metrics["action_sequence"]
    assert len([w for _, w in _notes(metrics, "release") if "opened" in w]) == 1
    assert metrics["box_target_error"] <= 0.05
    with log_file(LIGHT) as log:
        assert _series(log, "isWellBalanced")[1:].min() == 1.0  # the test never worried
    assert metrics["com_margin_min"] > 0.05 and metrics["zmp_inside"] == 1.0


def test_a_heavy_box_is_dropped_a_step_is_made_toward_the_critical_side_then_it_is_placed():
    metrics = passed_metrics(HEAVY)
    drop = _when(metrics, "release", "closures opened", 0)
    step = _when(metrics, "make_step", "walk to")
    regrab = _when(metrics, "grab", "closures closed", 1)
    placed = _when(metrics, "release", "closures opened", 1)
    carried = _when(metrics, "carry", "carry to", 0)
    assert carried < drop < carried + 4.0  # dropped during the move
    assert abs(step - drop) <= 0.01 and drop < regrab < placed
    with log_file(HEAVY) as log:
        time = _decision_times(log)
        before = (time > drop - PERSIST) & (time <= drop)
        # the equilibrium test fired: the capture point 5 cm or less from the border, lastingly
        assert _series(log, "isWellBalanced")[before].max() < THRESHOLD
        assert _series(log, "dCapture")[before].max() < 0.05
        at_drop = np.searchsorted(time, drop)
        assert _series(log, "boxHeight")[at_drop] > 0.02  # in the air
        feet = np.array([_series(log, "feetX"), _series(log, "feetY")])
    # 8 cm toward the toes' border (−x), where the load took the CoM
    np.testing.assert_allclose(feet[:, -1] - feet[:, at_drop], [-0.08, 0.0], atol=0.01)
    assert metrics["box_target_error"] <= 0.05
    assert metrics["steps_made"] == 1
    assert metrics["com_margin_min"] > 0.0 and metrics["zmp_inside"] == 1.0


BOX = "environment.objects.box"
VARIANTS = {  # --set overrides of decision_grab_near's box, and the time the mission takes
    "left": ((f"{BOX}.pose.position=[-0.43, -0.05, 0.595]",), 3.5),
    "right": ((f"{BOX}.pose.position=[-0.43, 0.05, 0.595]",), 3.5),
    "farther": ((f"{BOX}.pose.position=[-0.58, 0.0, 0.595]",), 8.0),
    "0.5 kg": ((f"{BOX}.mass=0.5",), 3.5),
    "1.5 kg": ((f"{BOX}.mass=1.5",), 3.5),
    "2.5 kg": ((f"{BOX}.mass=2.5",), 3.5),
}


def _variant_options(variant: str) -> tuple[str, ...]:
    sets, duration = VARIANTS[variant]
    options = [item for s in sets for item in ("--set", s)]
    return (*options, "--duration", str(duration), "--no-plots")


@pytest.mark.slow  # the twins: the near (0.1 kg, ahead) and far (a walk) tests above
@pytest.mark.parametrize("variant", sorted(VARIANTS))
def test_other_boxes_are_got_all_the_same(variant):
    metrics = passed_metrics(NEAR, *_variant_options(variant))
    sequence = metrics["action_sequence"]
    assert sequence.index("get_up") < sequence.index("grab") < sequence.index("lift")
    assert ("walk" in sequence) == (variant == "farther")  # only the farther box needs a walk
    assert metrics["box_rise"] == pytest.approx(LIFT, abs=0.015)


@pytest.mark.parametrize("name", RUNS)
def test_the_decision_plot_shows_interests_and_percepts(name):
    out = run_bundled(name)[2]
    assert_drawn(out / "plots" / "decision.png", (10.0, 6.5), DPI)
