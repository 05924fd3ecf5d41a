"""The iCub swings its ZMP (acceptance 1, thesis appendix B.2.2), in the simulator.

ZMP reference 0.02 sin(2πt) m along the lateral axis y, about the standing CoM's
projection; the CoM (x, y) preview task (Eq. 2.44, H = 1.7 s, R = 1e-6) has weight 1 and
a posture task (Kp = 10) weight 1e-4; eight closed foot contacts in the controller,
eight soft-finger contacts (μ = 1.5) in the world, gravity; 5 s. After the first second
the ZMP of the simulator's contact forces is within 5 mm RMS of the reference and
inside the support polygon of the loaded contacts; the robot does not fall.

Measured on daqp at dt = 0.01: 1.83 mm RMS. The LIPM's ZMP c − (h/g) c̈ of the
simulated CoM is within 0.65 mm of the reference; the rest is the upper body's rate of
angular momentum about the CoM, L̇/(m g), which the LIPM leaves out (the multi-body ZMP
with it matches the measured one to 0.05 µm).

Every backend runs the 5 s at dt = 0.01 (cvxopt, ≈ 19 s, is marked slow); daqp and
quadprog also run at dt = 0.005.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from tests.lqp.conftest import (
    BACKENDS,
    foot_contacts,
    settings,
    standing_configuration,
    standing_world,
)
from wbc.lqp import LQPController, planned_zmp
from wbc.model import RobotModel
from wbc.sim import ZMPMonitor
from wbc.tasks import JointTask, SinusoidalZMP, ZMPPreviewController, ZMPPreviewTask

AMPLITUDE, PERIOD = 0.02, 1.0  # [m], [s]
SLOW_BACKENDS = ("cvxopt",)


@dataclass
class SwingFigures:
    """What a swinging run measured, after the first second unless stated [m]."""

    zmp_rms: np.ndarray  # (x, y) RMS of measured − reference
    zmp_max: np.ndarray  # (x, y) largest |measured − reference|
    planned_gap_rms: float  # RMS of ‖planned − measured‖: controller's forces against world's
    worst_margin: float  # smallest signed distance of the ZMP to the support polygon (whole run)
    com_swing: float  # half the peak-to-peak lateral CoM motion
    root_drop: float  # largest drop of the root below standing (whole run)
    torque_ratio: float  # largest |τ| / τ_max applied (whole run)
    failures: int  # failed QPs (whole run)
    com_height: float  # standing CoM height, the LIPM's h


def run_swinging(backend: str, dt: float, duration: float = 5.0, **task_options) -> SwingFigures:
    model = RobotModel.icub()
    q0 = standing_configuration(model)
    model.update(q0, np.zeros(model.nv))
    com0 = model.com().copy()
    reference = SinusoidalZMP(AMPLITUDE, PERIOD, "y", center=com0[:2])
    preview = ZMPPreviewController(dt, float(com0[2]))
    swinging = ZMPPreviewTask("swinging", preview, reference, weight=1.0, **task_options)
    posture = JointTask("posture", kp=10.0, weight=1e-4)
    controller = LQPController(
        model, [swinging, posture], foot_contacts(), settings=settings(backend), dt=dt
    )
    world, adapter, contacts = standing_world(model, controller, q0)
    monitor = ZMPMonitor(contacts)
    monitor.init(world, np.zeros(0))
    planned, lateral, root_drop, torque_ratio = [], [], 0.0, 0.0
    for _ in range(int(round(duration / dt))):
        world.step(dt)
        monitor.update(dt)
        root_drop = max(root_drop, float(q0[2] - world.q[2]))
        torque_ratio = max(torque_ratio, float(np.max(np.abs(adapter.tau) / model.tau_max)))
        if root_drop > 0.05 or not controller.solution.success:
            break  # fallen or uncontrolled: the figures below fail the criteria
        planned.append(planned_zmp(controller))
        model.update(world.q, world.v)
        lateral.append(model.com()[1])
    times, zmp = monitor.times, monitor.zmp
    after = times > 1.0
    error = zmp[after] - reference.at(times[after])
    solved = len(planned)
    gap = np.linalg.norm(np.reshape(planned, (-1, 2)) - zmp[:solved], axis=1)[after[:solved]]
    lateral = np.asarray(lateral)[after[: len(lateral)]]
    return SwingFigures(
        zmp_rms=np.sqrt(np.mean(error**2, axis=0)) if after.any() else np.full(2, np.inf),
        zmp_max=np.abs(error).max(axis=0) if after.any() else np.full(2, np.inf),
        planned_gap_rms=float(np.sqrt(np.mean(gap**2))) if gap.size else np.inf,
        worst_margin=float(monitor.margin.min()),
        com_swing=float(np.ptp(lateral) / 2) if lateral.size else 0.0,
        root_drop=root_drop,
        torque_ratio=torque_ratio,
        failures=controller.failure_count,
        com_height=float(com0[2]),
    )


def check(figures: SwingFigures) -> None:
    assert figures.failures == 0
    assert figures.root_drop < 0.05  # did not fall
    assert figures.zmp_rms[1] < 5e-3  # measured 1.8-2.1 mm
    assert figures.zmp_rms[0] < 5e-3  # no reference motion along x: measured 0.002 mm
    assert figures.worst_margin > 0.0  # inside the support polygon at every step
    assert figures.torque_ratio <= 1.0
    # the controller's forces are the world's (the same ZMP within 0.5 mm)
    assert figures.planned_gap_rms < 5e-4
    # the CoM swings as the LIPM's, in phase, with amplitude 0.02 / (1 + ω² h / g)
    lipm = AMPLITUDE / (1 + (2 * np.pi / PERIOD) ** 2 * figures.com_height / 9.81)
    assert figures.com_swing == pytest.approx(lipm, rel=0.2)


@pytest.mark.parametrize(
    "backend",
    [pytest.param(b, marks=[pytest.mark.slow] * (b in SLOW_BACKENDS), id=b) for b in BACKENDS],
)
def test_icub_swings_its_zmp_on_the_reference(backend):
    check(run_swinging(backend, 0.01))


@pytest.mark.parametrize("backend", ["daqp", "quadprog"])
def test_icub_swings_at_half_the_period(backend):
    check(run_swinging(backend, 0.005))


def test_icub_swings_when_the_task_follows_the_preview_model_with_a_pd():
    check(run_swinging("daqp", 0.01, tracking="model", kp=50.0))
