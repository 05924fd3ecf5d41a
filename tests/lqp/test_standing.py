"""The iCub stands (acceptance 1, thesis appendix B.2.1), in the simulator.

Posture task on the 32 joints (Kp = 10, weight 1), eight closed foot contacts in the
controller, eight soft-finger contacts (μ = 1.5) in the world, gravity. The full
10 s at dt = 0.01 and 2 s at dt = 0.001 run in CI on daqp (the fastest backend);
every other backend runs 1 s and 0.2 s checking the same figures; the full runs on
every backend are marked slow.
"""

from __future__ import annotations

import pytest

from tests.lqp.conftest import BACKENDS, run_standing

CI_BACKEND = "daqp"


def _check(figures):
    assert figures["lowest_root"] > 0.55  # did not fall (root at 0.5975 m standing)
    assert figures["pelvis"] < 5e-3
    assert figures["com"] < 5e-3
    assert figures["weight_error"] < 1e-2
    assert figures["slide"] < 1e-3
    assert figures["torque_ratio"] <= 1.0


@pytest.mark.parametrize("dt, duration", [(0.01, 10.0), (0.001, 2.0)])
def test_icub_stands_on_the_fast_backend(fresh_icub, dt, duration):
    figures = run_standing(fresh_icub, CI_BACKEND, dt, duration)
    _check(figures)
    assert figures["failures"] == 0


@pytest.mark.parametrize("backend", [b for b in BACKENDS if b != CI_BACKEND])
@pytest.mark.parametrize("dt, duration", [(0.01, 1.0), (0.001, 0.2)])
def test_icub_stands_on_every_backend_short(fresh_icub, backend, dt, duration):
    _check(run_standing(fresh_icub, backend, dt, duration))


@pytest.mark.slow
@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("dt, duration", [(0.01, 10.0), (0.001, 2.0)])
def test_icub_stands_on_every_backend(fresh_icub, backend, dt, duration):
    _check(run_standing(fresh_icub, backend, dt, duration))
