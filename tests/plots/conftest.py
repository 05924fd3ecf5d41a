"""A run log to plot: 0.3 s of the standing iCub, with the runner's groups (runlog contract).

The world is the standing iCub of ``tests/lqp/conftest.py`` (eight soft-finger foot
contacts on the floor, LQP torque control) plus a fixed sphere in front of the left hand
and a hand–sphere contact pair (a non-floor distance, as in thesis Fig. 3.13). The
controller has four tasks whose weights span 1e-5 … 0.3: a posture, a spine, a hand reach
towards the sphere, and a CoM task whose weight rises from 1e-5 to 0.1 over 0.1 s (Eq. 2.50),
announced by an event. The simulator's ``Hdf5Logger`` records the run; the groups the
experiment runner adds (``/control``, ``/com``, ``/zmp``, ``/support_polygon``, ``/events``,
``/scene``) are recorded through its channels, datasets and attributes, row by row with
the contract's convention (row i: the step that ended at ``timeline[i]``; row 0: zeros,
NaN, False).
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import h5py
import numpy as np
import pinocchio as pin
import pytest

from tests.lqp.conftest import foot_contacts, standing_configuration, standing_world
from wbc.model import FixedBody, RobotModel

DT = 0.01
DURATION = 0.3
#: The sphere the left hand reaches for: its centre 0.12 m ahead of the palm (−x: forward).
OBSTACLE_RADIUS = 0.04
OBSTACLE_AHEAD = 0.12
COM_RAMP = (0.1, 0.1)  # start, duration [s] of the CoM weight's rise
TASK_WEIGHTS = {"posture": 1e-2, "spine": 0.05, "reach": 0.3, "com": (1e-5, 0.1)}


def _palm_position() -> np.ndarray:
    model = RobotModel.icub()
    q = standing_configuration(model)
    model.update(q, np.zeros(model.nv))
    return model.frame_position("l_hand_palm").copy()


def _tasks(model: RobotModel, obstacle: np.ndarray):
    from wbc.tasks import CoMTask, FrameTask, JointTask, WeightSchedule

    com = CoMTask("com", kp=10.0, weight=WeightSchedule.transition(
        *TASK_WEIGHTS["com"], COM_RAMP[0], COM_RAMP[1]))
    return [
        JointTask("posture", kp=10.0, weight=TASK_WEIGHTS["posture"]),
        JointTask("spine", ["torso_pitch", "torso_roll", "torso_yaw"], kp=10.0,
                  weight=TASK_WEIGHTS["spine"]),
        FrameTask("reach", "l_hand_palm", components="position", target=obstacle, kp=10.0,
                  weight=TASK_WEIGHTS["reach"]),
        com,
    ]


def _record_runner_groups(logger, model, controller, floor_contacts) -> None:
    """The runner's per-row groups as logger channels (contract of the run log)."""
    from wbc.sim import measured_zmp

    na, npoints = model.na, len(floor_contacts)

    def solution_field(field: str, empty):
        return lambda: empty if controller.solution is None else getattr(controller.solution, field)

    logger.add_channel("control/tau", solution_field("torque", np.zeros(na)), (na,))
    logger.add_channel("control/success", solution_field("success", False), (), bool)
    for timing in ("update_time", "build_time", "solve_time"):
        logger.add_channel(f"control/{timing}", solution_field(timing, 0.0))
    for name, task in controller.tasks.items():
        def weight(task=task) -> float:
            solution = controller.solution
            return 0.0 if solution is None or not task.active else task.weight_at(solution.t)
        logger.add_channel(f"control/tasks/{name}/weight", weight)
        logger.add_channel(f"control/tasks/{name}/active", lambda task=task: task.active, (), bool)
        logger.group_attrs[f"control/tasks/{name}"] = dict(
            type=type(task).__name__, level=task.level, frame=getattr(task, "frame", ""),
            components=json.dumps(list(getattr(task, "components", ()))))
    for name, contact in controller.contacts.items():
        def force(name=name) -> np.ndarray:
            solution = controller.solution
            return np.zeros(3) if solution is None else solution.wrenches.get(name, np.zeros(3))
        logger.add_channel(f"control/contacts/{name}/force", force, (3,))
        logger.add_channel(f"control/contacts/{name}/closed", lambda c=contact: c.closed, (), bool)
        logger.group_attrs[f"control/contacts/{name}"] = {"frame": contact.frame}

    logger.add_channel("com", lambda: model.com().copy(), (3,))
    measure = {"row": -1, "value": None}

    def support():  # one measurement per row, shared by the two channels
        if measure["row"] != logger.rows:
            stepped = logger.rows > 0
            measure["row"], measure["value"] = logger.rows, (
                measured_zmp(floor_contacts) if stepped else None)
        return measure["value"]

    def zmp() -> np.ndarray:
        found = support()
        return np.full(3, np.nan) if found is None else np.r_[found[0], 0.0]

    def polygon() -> np.ndarray:
        vertices = np.full((npoints, 2), np.nan)
        found = support()
        if found is not None:
            hull = found[1].vertices
            vertices[: len(hull)] = hull
        return vertices

    logger.add_channel("zmp", zmp, (3,))
    logger.add_channel("support_polygon", polygon, (npoints, 2))


def simulate_standing_log(path: Path) -> Path:
    """Simulate :data:`DURATION` s of the scene (module docstring) and write its run log."""
    from wbc.lqp import LQPController
    from wbc.model.icub import FOOT_CONTACTS
    from wbc.sim import Hdf5Logger, Point, Sphere, simulate
    from wbc.solvers import SolverSettings

    obstacle = _palm_position() + np.array([-OBSTACLE_AHEAD, 0.0, 0.0])
    sphere = FixedBody("obstacle", placement=pin.SE3(np.eye(3), obstacle))
    model = RobotModel.icub(objects=(sphere,))
    q0 = standing_configuration(model)
    controller = LQPController(model, _tasks(model, obstacle), foot_contacts(),
                               settings=SolverSettings(backend="daqp"), dt=DT)
    world, _, floor_contacts = standing_world(model, controller, q0)
    world.add_contact(Point("l_hand_palm", "l_hand_palm"),
                      Sphere("obstacle", "obstacle", radius=OBSTACLE_RADIUS), mu=0.5,
                      name="hand_obstacle")
    logger = Hdf5Logger(path, frames=tuple(FOOT_CONTACTS))
    _record_runner_groups(logger, model, controller, floor_contacts)
    logger.attrs.update(run_format="wbc.run/1", experiment="standing", dt=DT,
                        description="the standing iCub reaching towards a sphere",
                        config=json.dumps({"duration": DURATION, "dt": DT}))
    start, duration = COM_RAMP
    events = [{"t": start, "event": "balance",
               "actions": [f"com weight 1e-5 → 0.1 in {duration} s"]}]
    logger.group_attrs["events"] = {"log": json.dumps(events)}
    logger.group_attrs["scene/floor"] = {"height": 0.0, "rgba": np.array([0.8, 0.8, 0.8, 1.0])}
    logger.group_attrs["scene/objects/obstacle"] = dict(
        geometry="sphere", radius=OBSTACLE_RADIUS, frame="obstacle",
        rgba=np.array([0.8, 0.2, 0.2, 1.0]))
    steps = int(round(DURATION / DT))
    simulate(world, np.linspace(0.0, steps * DT, steps + 1), [logger])
    return path


def png_pixels(path: Path) -> np.ndarray:
    """The decoded PNG (height, width, RGBA in [0, 1]); raises if ``path`` is not a PNG."""
    from matplotlib import image

    with open(path, "rb") as file:
        assert file.read(8) == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG file"
    return image.imread(path)


def ink_fraction(pixels: np.ndarray) -> float:
    """Fraction of pixels that are not white (some channel below 0.9)."""
    return float(np.mean(np.any(pixels[..., :3] < 0.9, axis=-1)))


def colour_fraction(pixels: np.ndarray) -> float:
    """Fraction of coloured pixels (channels differ by > 0.25): data lines, not black text.

    An axes with its frame, ticks, labels and title but no data has none (measured: 0 of
    576 000 pixels); the sparsest plot here, one flat line, has 0.28 %.
    """
    rgb = pixels[..., :3]
    return float(np.mean(rgb.max(axis=-1) - rgb.min(axis=-1) > 0.25))


def assert_drawn(path: Path, size: tuple[float, float], dpi: int) -> None:
    """``path``: a PNG of ``size`` [in] at ``dpi``, ink > 1 %, coloured data > 0.1 %."""
    pixels = png_pixels(path)
    width, height = size
    assert pixels.shape[:2] == (round(height * dpi), round(width * dpi)), path.name
    assert ink_fraction(pixels) > 0.01, f"{path.name} is blank"
    assert colour_fraction(pixels) > 1e-3, f"{path.name} shows no data line"


@pytest.fixture(scope="session")
def standing_log(tmp_path_factory) -> Path:
    """The run log of :func:`simulate_standing_log` (shared, read-only)."""
    return simulate_standing_log(tmp_path_factory.mktemp("standing") / "log.h5")


@pytest.fixture
def edited_log(standing_log, tmp_path):
    """A function ``edit(change) -> path``: a copy of the log changed by ``change(h5py.File)``."""

    def edit(change) -> Path:
        copy = tmp_path / "log.h5"
        shutil.copyfile(standing_log, copy)
        with h5py.File(copy, "a") as file:
            change(file)
        return copy

    return edit

