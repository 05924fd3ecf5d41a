"""Shared fixtures of the controller tests: backends and their tolerances, the standing iCub."""

from __future__ import annotations

import numpy as np
import pytest

from tests.serial_arm import serial_arm
from wbc.lqp import PointContact
from wbc.model import RobotModel
from wbc.model.icub import FOOT_CONTACTS, root_on_floor
from wbc.solvers import FINEST_TOLERANCE, SolverSettings, available_backends

BACKENDS = available_backends()

#: Solver tolerance used by the tests, per backend (ADMM stalls below 1e-9 on the iCub).
TOLERANCE = dict(FINEST_TOLERANCE)

FOOT_POINTS: tuple[str, ...] = (*FOOT_CONTACTS["l_sole"], *FOOT_CONTACTS["r_sole"])
#: Standing posture within the joint limits (the neutral elbow is below its limit).
STANDING_JOINTS = {
    "l_shoulder_roll": 0.4, "r_shoulder_roll": 0.4, "l_elbow": 0.5, "r_elbow": 0.5,
}
MU = 1.5


def settings(backend: str, tolerance: float | None = None) -> SolverSettings:
    return SolverSettings(backend=backend, tolerance=tolerance or TOLERANCE[backend])


def foot_contacts(npan: int = 8) -> list[PointContact]:
    """The eight closed foot contacts of the controller (frames of the same names)."""
    return [PointContact(name, name, mu=MU, npan=npan) for name in FOOT_POINTS]


def standing_configuration(model: RobotModel, joints: dict | None = None) -> np.ndarray:
    return model.configuration(joints={**STANDING_JOINTS, **(joints or {})}, root=root_on_floor())


@pytest.fixture
def fresh_icub() -> RobotModel:
    """A model of its own (closed-loop tests share it with a world)."""
    return RobotModel.icub()


@pytest.fixture
def arm() -> RobotModel:
    return serial_arm(gravity=(0.0, 0.0, 0.0))


@pytest.fixture
def heavy_arm() -> RobotModel:
    return serial_arm()


def exact_solution(problem, cutoff: float = 1e-9) -> np.ndarray:
    """Oracle: the limit ω0 → 0 of the weighted problem, inequalities ignored.

    Among the minimisers of Σ ω² ‖A x − b‖² subject to the equalities, the one of least
    norm ‖x‖ (what the regularisation T0 selects): with x0 the least-norm solution of the
    equalities and Z an orthonormal basis of their null space, x = x0 + Z (E Z)⁺ (f − E x0)
    by SVD, singular values below ``cutoff``·σ_max dropped. No normal equations are
    formed, so the accuracy is that of the SVD. Valid when no inequality is active at
    the optimum (see :func:`strictly_feasible`).
    """
    import scipy.linalg

    constraints = problem.constraints
    objectives = [o for level in problem.levels for o in level if o.weight > 0.0]
    A, b = constraints.A, constraints.b
    particular = np.linalg.pinv(A, rcond=1e-10) @ b
    basis = scipy.linalg.null_space(A, rcond=1e-10)
    rows = np.vstack([o.weight * o.A for o in objectives]) @ basis
    rhs = np.concatenate([o.weight * (o.b - o.A @ particular) for o in objectives])
    return particular + basis @ (np.linalg.pinv(rows, rcond=cutoff) @ rhs)


def strictly_feasible(problem, x: np.ndarray, margin: float = 1e-6) -> bool:
    """No inequality or bound of ``problem`` is active (or violated) at ``x``."""
    c = problem.constraints
    inside = True
    if c.G is not None:
        inside &= bool(np.all(c.G @ x < c.h - margin))
    return inside and bool(np.all(x > c.lb + margin)) and bool(np.all(x < c.ub - margin))


def standing_world(model: RobotModel, controller, q: np.ndarray):
    """A world with gravity, the controller and eight soft-finger foot contacts (μ = 1.5)."""
    from wbc.sim import Plane, Point, TorqueController, WeightController, World

    world = World(model, q=q)
    world.add_controller(WeightController())
    adapter = world.add_controller(TorqueController(controller))
    floor = Plane("floor", "universe")
    contacts = [world.add_contact(Point(name, name), floor, mu=MU, name=name) for name in FOOT_POINTS]
    return world, adapter, contacts


def run_standing(model: RobotModel, backend: str, dt: float, duration: float, **controller_options):
    """Simulate the standing iCub (thesis appendix B.2.1) and measure the acceptance figures.

    Returns a dict: largest pelvis (root) and CoM displacement [m], largest relative
    error of Σ f_z to the weight, largest horizontal slide of a foot point [m], largest
    |τ|/τ_max, number of failed QPs, lowest root height [m].
    """
    from wbc.lqp import LQPController
    from wbc.tasks import JointTask

    q0 = standing_configuration(model)
    controller = LQPController(model, [JointTask("posture", kp=10.0, weight=1.0)], foot_contacts(),
                               settings=SolverSettings(backend=backend), dt=dt, **controller_options)
    world, adapter, contacts = standing_world(model, controller, q0)
    model.update(q0, np.zeros(model.nv))
    com0 = model.com()
    points0 = np.array([model.frame_position(name) for name in FOOT_POINTS])
    weight = model.total_mass * 9.81
    figures = dict(pelvis=0.0, com=0.0, weight_error=0.0, slide=0.0, torque_ratio=0.0, lowest_root=np.inf)
    for _ in range(int(round(duration / dt))):
        world.step(dt)
        model.update(world.q, world.v)
        points = np.array([model.frame_position(name) for name in FOOT_POINTS])
        vertical = sum(contact.force[2] for contact in contacts)
        figures["pelvis"] = max(figures["pelvis"], float(np.linalg.norm(world.q[:3] - q0[:3])))
        figures["com"] = max(figures["com"], float(np.linalg.norm(model.com() - com0)))
        figures["weight_error"] = max(figures["weight_error"], abs(vertical / weight - 1.0))
        figures["slide"] = max(figures["slide"], float(np.max(np.linalg.norm((points - points0)[:, :2], axis=1))))
        figures["torque_ratio"] = max(figures["torque_ratio"], float(np.max(np.abs(adapter.tau) / model.tau_max)))
        figures["lowest_root"] = min(figures["lowest_root"], float(world.q[2]))
    figures["failures"] = controller.failure_count
    return figures
