"""Standing up from a chair (thesis §3.1.1) and the seat's removal (§3.4.2), through ``wbc run``.

The iCub sits on a 0.238 m seat behind it (hips and knees at 80°, soles flat), its CoM
behind its feet. The CoM task (0 → 1 in 0.25 s at 0.2 s) brings the CoM above the middle
of the feet; when its projection enters the feet's polygon the seat is left:

- ``standup``: the seat contacts open at once (Fig. 3.3, the abrupt case of §3.4.2);
- ``standup_soft``: the seat forces are servoed to zero (ω 0 → 1 in 0.5 s), then the
  contacts open and their zero-acceleration tasks fade (1 → 0 in 0.5 s), then the
  postures change (Fig. 3.19);
- ``standup_rate_limit``: abrupt, with |τ̇| ≤ 100 N·m/s (Eq. 2.49, Fig. 3.20).

Criteria: standing within 3 s (pelvis within 2 cm of the standing posture's root height),
CoM inside the feet's polygon with margin, no seat force after the release, the soft
removal's largest torque jump ≤ 1/5 of the abrupt one's, the rate limit never exceeded.
"""

from __future__ import annotations

import numpy as np
import pytest

from tests.experiments.runs import log_file, passed_metrics
from tests.lqp.conftest import BACKENDS, TOLERANCE
from tests.plots.conftest import assert_drawn
from tests.scenarios.conftest import CONFIGS, run_bundled
from wbc.model.shapes import model_shape_distance
from wbc.model.support import SupportPolygon
from wbc.plots import DPI, RunLog
from wbc.plots.transition_comparison import (
    COLUMN_WIDTH,
    HEIGHT,
    plot_transition_comparison,
    torque_jumps,
)
from wbc.scenarios import Experiment

ABRUPT, SOFT, RATE = "standup", "standup_soft", "standup_rate_limit"
RUNS = (ABRUPT, SOFT, RATE)
FEET = ["lf1", "lf2", "lf3", "lf4", "rf1", "rf2", "rf3", "rf4"]
SEAT = ["l_gluteal", "r_gluteal"]
RATE_BOUND = 100.0 * 0.01  # τ̇_max dt of standup_rate_limit [N·m]


@pytest.fixture(scope="module")
def seated() -> Experiment:
    """The stand-up experiment built at its initial state (not run)."""
    return Experiment.from_file(CONFIGS[ABRUPT])


def test_the_robot_sits_on_the_seat_behind_it_with_its_soles_on_the_floor(seated):
    model = seated.model
    for foot in FEET:
        assert model.frame_position(foot)[2] == pytest.approx(0.0, abs=1e-5)  # flat to 10 µm
    chair = seated.scene.shapes["chair"]
    for name in SEAT:
        contact = seated.scene.contacts[name]
        assert abs(model_shape_distance(model, contact.shapes[0], chair).distance) < 1e-4
        assert model.frame_position(name)[0] > max(model.frame_position(f)[0] for f in FEET)
    joints = seated.posture
    for side in "lr":
        assert joints[f"{side}_knee"] == pytest.approx(-np.radians(80.0), abs=1e-5)
        assert joints[f"{side}_hip_pitch"] == pytest.approx(np.radians(80.0), abs=1e-5)
    # the chair is behind (+x: the iCub faces −x) and the CoM behind the feet
    assert model.frame_position("chair")[0] > seated.q0[0]
    feet = SupportPolygon.from_points(np.array([model.frame_position(f) for f in FEET]))
    assert feet.signed_distance(model.com()[:2]) < -0.05


def test_the_standing_height_is_the_bundled_standing_posture_root_height():
    standing = Experiment.from_file(CONFIGS["standing"])
    for name in RUNS:
        assert passed_metrics(name)["standing_height"] == pytest.approx(standing.q0[2], abs=1e-9)


@pytest.mark.parametrize("name", RUNS)
def test_the_robot_ends_standing_within_3_s_its_com_over_the_feet(name):
    metrics = passed_metrics(name)
    assert metrics["qp_failures"] == 0
    assert metrics["time_to_stand"] <= 3.0
    assert metrics["pelvis_height_error"] < 0.02
    assert metrics["final_com_margin"] > 0.05  # the feet's polygon is 0.13 m deep
    with log_file(name) as log:
        com = log["com"][-1, :2]
        points = np.array([log[f"frames/{f}"][-1, :3] for f in FEET])
    assert SupportPolygon.from_points(points).signed_distance(com) > 0.05


@pytest.mark.parametrize("name", RUNS)
def test_the_seat_is_left_when_the_com_enters_the_feet_polygon(name):
    metrics = passed_metrics(name)
    trigger = metrics["events"][0]
    with log_file(name) as log:
        timeline = log["timeline"][()]
        row = int(np.argmin(np.abs(timeline - trigger["t"])))
        feet = np.array([log[f"frames/{f}"][row, :3] for f in FEET])
        polygon = SupportPolygon.from_points(feet)
        assert polygon.signed_distance(log["com"][row, :2]) >= 0.0
        assert polygon.signed_distance(log["com"][row - 1, :2]) < 0.0
    assert 0.5 < trigger["t"] < 1.2  # the thesis's contact breaks at ≈ 0.7-0.9 s


@pytest.mark.parametrize("name", RUNS)
def test_the_seat_bears_no_force_after_the_release(name):
    metrics = passed_metrics(name)
    release = metrics["release_time"]
    assert metrics["seat_force_after_release"] == 0.0
    with log_file(name) as log:
        after = log["timeline"][()] > release + 1e-9
        for seat in SEAT:
            assert np.all(log[f"constraints/{seat}/force"][after] == 0.0)
            assert np.abs(log[f"control/contacts/{seat}/force"][after]).max() < 1e-9  # [N]
            assert not np.any(log[f"control/contacts/{seat}/closed"][after])


def test_the_abrupt_removal_makes_the_largest_torque_jump_at_the_release():
    metrics = passed_metrics(ABRUPT)
    assert metrics["max_torque_jump_time"] == pytest.approx(metrics["release_time"], abs=1e-9)
    assert metrics["max_torque_jump"] > 5.0  # [N·m], against ≈ 1 N·m elsewhere
    assert metrics["seat_force_at_release"] > 40.0  # the seat still bore ≈ 66 N


def test_the_soft_removal_cuts_the_largest_torque_jump_fivefold():
    abrupt, soft = passed_metrics(ABRUPT), passed_metrics(SOFT)
    assert soft["max_torque_jump"] <= abrupt["max_torque_jump"] / 5.0


def test_the_soft_removal_follows_the_thesis_sequence():
    metrics = passed_metrics(SOFT)
    times = {event["event"]: event["t"] for event in metrics["events"]}
    assert times["release_seat"] == pytest.approx(times["unload_seat"] + 0.5, abs=1e-9)
    assert times["stand"] == pytest.approx(times["release_seat"] + 0.5, abs=1e-9)
    assert metrics["release_time"] == pytest.approx(times["release_seat"], abs=1e-9)
    # the force tasks emptied the seat before it was opened
    assert metrics["seat_force_at_release"] < 1.0
    with log_file(SOFT) as log:
        timeline = log["timeline"][()]
        before = (timeline > times["release_seat"] - 0.05) & (timeline <= times["release_seat"])
        for seat in SEAT:
            force = log[f"control/contacts/{seat}/force"][before]
            assert np.all(np.linalg.norm(force, axis=1) < 1.0)
        weight = log["control/tasks/l_seat_acceleration/weight"][()]
        assert weight[timeline <= times["release_seat"]][1:].min() == 1.0
        assert weight[-1] == pytest.approx(1e-6)


@pytest.mark.parametrize("backend", BACKENDS)
def test_every_backend_empties_and_leaves_the_seat_alike(backend):
    # the soft removal's first 1.45 s: the CoM's rise, the unloading, the release; at each
    # backend's test tolerance (ADMM stalls below 1e-9); OSQP's ADMM needs more than its
    # 4000 default iterations in the step after the release
    options = ["--duration", "1.45", "--backend", backend, "--no-plots", "--set", "expect={}",
               "--set", f"controller.tolerance={TOLERANCE[backend]}"]
    if backend == "osqp":
        options += ["--set", "controller.max_iterations=20000"]
    code, metrics, _ = run_bundled(SOFT, *options)
    reference = passed_metrics(SOFT)
    assert code == 0 and metrics["error"] is None and metrics["qp_failures"] == 0
    assert metrics["release_time"] == pytest.approx(reference["release_time"], abs=1e-9)
    assert metrics["seat_force_at_release"] < 1.0
    assert metrics["max_torque_jump"] <= passed_metrics(ABRUPT)["max_torque_jump"] / 5.0


def test_the_torque_rate_limit_is_never_exceeded():
    metrics = passed_metrics(RATE)
    assert metrics["max_torque_jump"] <= RATE_BOUND * (1.0 + 1e-6)
    with RunLog(run_bundled(RATE)[2] / "log.h5") as log:
        jumps = torque_jumps(log)[2:]
    assert np.all(jumps <= RATE_BOUND * (1.0 + 1e-6))
    # the release's jump is spread over several steps at the bound
    assert np.count_nonzero(jumps > 0.99 * RATE_BOUND) >= 4


def test_only_the_rate_limited_removal_sinks_into_the_opened_seat():
    # §2.3.6.2: Eq. 2.49 keeps τ continuous but lets the robot drop while τ catches up
    assert passed_metrics(ABRUPT)["seat_clearance"] > -1e-3
    assert passed_metrics(SOFT)["seat_clearance"] > -1e-3
    assert passed_metrics(RATE)["seat_clearance"] < -5e-3


def test_the_comparison_figure_shows_the_three_runs(tmp_path):
    logs = {title: run_bundled(name)[2] / "log.h5" for title, name in
            (("abrupt", ABRUPT), ("soft", SOFT), ("rate limit", RATE))}
    path = plot_transition_comparison(logs, tmp_path / "standup_transitions.png")
    assert_drawn(path, (COLUMN_WIDTH * 3, HEIGHT), DPI)
