"""The iCub walks in the simulator (thesis §3.1.2 and appendix B.2.3).

Scenarios: walk 0.5 m forward and stop (step length 0.08, side 0.05, height 0.01 m, step
time 0.8 s, ratio 0.7; posture weight 1e-2, walking weight 1), then with a spine task
(1e-1) and a pelvis height/orientation task (1); go 0.2 m forward with 0.05 m steps, 0.1 m
sideways, 0.2 m backward and a 90° turn in place (posture weight 1e-4, as in B.2.3). Each must
reach its goal without falling, sliding or losing its ZMP (:func:`check_walk`).

CI runs every scenario on daqp at dt = 0.01 (3-8 s each), and the first one on clarabel
and at dt = 0.005; every scenario on clarabel and at dt = 0.005 is marked slow. With the
posture at ω = 1e-4 only daqp solves every step: clarabel, piqp and proxqp stop short
of their tolerance (the second-backend runs use the posture weight of §3.1.2, 1e-2, at
which clarabel solves every step). quadprog is not used: it reports "no solution found"
from the first lift-off on QPs that daqp, clarabel, piqp and proxqp solve; piqp and
proxqp fail 1 and 9 steps of the 0.5 m walk (solver-layer matters).
"""

from __future__ import annotations

import functools
import math

import pytest

from tests.walking.conftest import WalkFigures, check_walk, run_walk
from wbc.tasks import StepParameters

CI_BACKEND = "daqp"
SECOND_BACKEND = "clarabel"
SCENARIOS = {
    "forward": dict(displacement=(0.5, 0.0)),
    "forward_upper_body": dict(displacement=(0.5, 0.0), upper_body_tasks=True),
    "short_steps": dict(displacement=(0.2, 0.0), parameters=StepParameters(length=0.05),
                        posture_weight=1e-4),
    "backward": dict(displacement=(-0.2, 0.0), posture_weight=1e-4),
    "sideways": dict(displacement=(0.0, 0.1), posture_weight=1e-4),
    "turn": dict(turn=math.pi / 2, posture_weight=1e-4),
}
#: τ̇ limit of the torque-jump test [N·m/s] (2 N·m per step at dt = 0.01).
TORQUE_RATE_LIMIT = 200.0


@functools.lru_cache(maxsize=None)
def walk(scenario: str, backend: str = CI_BACKEND, dt: float = 0.01, **options) -> WalkFigures:
    """One walk, run once per session (several tests read its figures)."""
    return run_walk(backend=backend, dt=dt, **{**SCENARIOS[scenario], **options})


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_walk_on_the_fast_backend(scenario):
    check_walk(walk(scenario))


def test_upper_body_tasks_reduce_the_pitch_oscillation():
    plain, stiffened = walk("forward"), walk("forward_upper_body")
    # measured: 0.047 rad RMS (0.18 rad peak to peak) without, 0.0014 (0.0056) with
    assert stiffened.pitch_rms < 0.2 * plain.pitch_rms
    assert stiffened.pitch_range < plain.pitch_range


@pytest.mark.parametrize("backend, dt", [(SECOND_BACKEND, 0.01), (CI_BACKEND, 0.005)])
def test_forward_walk_on_a_second_backend_and_at_half_the_period(backend, dt):
    check_walk(walk("forward", backend, dt))


@pytest.mark.slow
@pytest.mark.parametrize("scenario", SCENARIOS)
def test_every_walk_at_half_the_period(scenario):
    check_walk(walk(scenario, CI_BACKEND, 0.005))


@pytest.mark.slow
@pytest.mark.parametrize("scenario", SCENARIOS)
def test_every_walk_on_a_second_backend(scenario):
    # posture at ω = 1e-2 (§3.1.2): at B.2.3's 1e-4 (ω² = 1e-8 against ω0² = 1e-14) clarabel
    # stops at AlmostSolved/NumericalError from the first swing on, and so do piqp and proxqp
    check_walk(walk(scenario, SECOND_BACKEND, 0.01, posture_weight=1e-2))


def test_torque_jumps_at_contact_switches_stay_within_the_rate_limit():
    free = walk("short_steps")
    limited = walk("short_steps", torque_rate_limit=TORQUE_RATE_LIMIT)
    step_bound = TORQUE_RATE_LIMIT * 0.01
    # without the limit, a contact switch moves some torque by more than the bound
    assert free.switch_jump > 1.5 * step_bound
    check_walk(limited)
    assert limited.switch_jump <= step_bound + 1e-6
    assert limited.other_jump <= step_bound + 1e-6
