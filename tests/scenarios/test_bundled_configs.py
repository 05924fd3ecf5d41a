"""Every bundled experiment runs headless through ``wbc run`` and meets its criteria.

The walking criteria are those of the walking experiments (thesis §3.1.2, appendix B.2.3;
see tests/walking): goal within 3 cm and 0.05 rad, pelvis drop < 5 cm, no stance slide
above 5 mm, one apex per footstep within 3 mm of the step height, ZMP inside the support
polygon ≥ 99 % of the steps, the QP's torques within their limits, no failed QP.
"""

from __future__ import annotations

import math

import pytest

from tests.lqp.conftest import BACKENDS, TOLERANCE
from tests.scenarios.conftest import CONFIGS, run_bundled

WALKS = ("walking", "walking_pelvis_spine", "walking_short", "walking_side", "walking_backward",
         "turning")
GOALS = {  # (forward, leftward) [m], turn [rad] of each walk
    "walking": ((0.5, 0.0), 0.0), "walking_pelvis_spine": ((0.5, 0.0), 0.0),
    "walking_short": ((0.2, 0.0), 0.0), "walking_side": ((0.0, 0.1), 0.0),
    "walking_backward": ((-0.2, 0.0), 0.0), "turning": ((0.0, 0.0), math.pi / 2),
}


def test_the_bundled_configs_are_the_documented_ones():
    assert set(CONFIGS) >= {"standing", "swinging", *WALKS}


@pytest.mark.parametrize("name", sorted(CONFIGS))
def test_bundled_config_passes_its_own_expectations(name):
    code, metrics, out = run_bundled(name)
    assert code == 0, metrics["expect"]
    assert metrics["passed"] and metrics["error"] is None
    assert (out / "log.h5").stat().st_size > 0
    assert metrics["qp_failures"] == 0


@pytest.mark.parametrize("name", WALKS)
def test_walk_meets_the_walking_criteria(name):
    _, metrics, _ = run_bundled(name)
    assert metrics["goal_error"] < 0.03
    assert metrics["heading_error"] < 0.05
    assert metrics["pelvis_drop"] < 0.05
    assert metrics["stance_slide"] < 5e-3
    assert len(metrics["apexes"]) == metrics["footsteps"] > 0
    assert all(abs(apex - 0.01) <= 3e-3 for apex in metrics["apexes"])
    assert metrics["zmp_inside"] >= 0.99
    assert metrics["qp_torque_ratio"] <= 1.0 + 1e-6
    walk = metrics["events"][0]
    assert walk["event"] == "walking_start" and walk["t"] == 0.0


def test_walks_go_where_their_configs_say():
    for name, ((forward, leftward), turn) in GOALS.items():
        _, metrics, _ = run_bundled(name)
        x0, y0, heading0 = metrics["walk_start"]
        x1, y1, heading1 = metrics["walk_goal"]
        c, s = math.cos(heading0), math.sin(heading0)
        # forward along the soles' heading, leftward 90° to it (the iCub faces −x)
        assert x1 - x0 == pytest.approx(c * forward - s * leftward, abs=1e-9), name
        assert y1 - y0 == pytest.approx(s * forward + c * leftward, abs=1e-9), name
        assert heading1 - heading0 == pytest.approx(turn, abs=1e-9), name


def test_the_upper_body_tasks_steady_the_chest_during_the_walk():
    # thesis Figs. 3.6-3.7: the spine and pelvis tasks cut the upper body's pitch oscillation
    plain, stiffened = run_bundled("walking")[1], run_bundled("walking_pelvis_spine")[1]
    assert stiffened["pitch_rms"] < 0.2 * plain["pitch_rms"]


def test_standing_meets_the_standing_criteria():
    _, metrics, _ = run_bundled("standing")
    assert metrics["pelvis_displacement"] < 5e-3
    assert metrics["weight_error"] < 0.01
    assert metrics["foot_slide"] < 1e-3
    assert metrics["torque_ratio"] <= 1.0


def test_swinging_meets_the_swinging_criteria():
    _, metrics, _ = run_bundled("swinging")
    assert metrics["zmp_rms_y"] < 5e-3 and metrics["zmp_rms_x"] < 5e-3
    assert metrics["zmp_worst_margin"] > 0.0
    assert metrics["root_drop"] < 0.05
    assert metrics["com_swing"] == pytest.approx(metrics["lipm_com_swing"], rel=0.2)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("name", ["standing", "swinging", "walking"])
def test_bundled_configs_run_on_every_backend(name, backend):
    # the first 1.2 s: standing still, the first swing of the ZMP, the walk's initial double
    # support and first lift-off; each backend at its test tolerance (ADMM stalls below 1e-9)
    code, metrics, _ = run_bundled(name, "--duration", "1.2", "--backend", backend,
                                   "--set", f"controller.tolerance={TOLERANCE[backend]}",
                                   "--no-plots", "--set", "expect={}")
    assert metrics["error"] is None
    assert metrics["qp_failures"] == 0, metrics["first_failure_time"]
    assert metrics["root_drop"] < 0.01 and code == 0
