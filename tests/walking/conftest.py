"""The walking iCub in the simulator (thesis §3.1.2, appendix B.2.3) and its acceptance figures.

Scene: the iCub on a floor plane with gravity, eight SoftFingerContact foot points
(μ = 1.5) in the world and the same eight point contacts in the LQP controller; the
walking behaviour switches the controller's contacts. Standing posture: knees bent
(hip pitch 0.15, knee −0.3, ankle pitch −0.15 rad: a flat foot under an upright trunk),
arms off the body. Straight knees are singular for walking, and deeper bends (0.3, −0.6,
−0.3) load the knees to 0.95-0.995 of their 30 N·m and made the QP infeasible for a few
steps at the start of a backward walk; this bend keeps the knees below ~0.75 of their limit.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from tests.lqp.conftest import FOOT_POINTS, MU, settings
from wbc.lqp import BehaviourController, LQPController, PointContact
from wbc.model import RobotModel
from wbc.model.support import SupportPolygon, zmp_from_point_forces
from wbc.tasks import FrameTask, JointTask, StepParameters, Walking
from wbc.tasks.walking_pattern import mean_heading, yaw_of

KNEE_BEND = 0.15
WALKING_POSTURE = {
    "l_hip_pitch": KNEE_BEND, "r_hip_pitch": KNEE_BEND,
    "l_knee": -2 * KNEE_BEND, "r_knee": -2 * KNEE_BEND,
    "l_ankle_pitch": -KNEE_BEND, "r_ankle_pitch": -KNEE_BEND,
    "l_shoulder_roll": 0.4, "r_shoulder_roll": 0.4, "l_elbow": 0.5, "r_elbow": 0.5,
}
#: Upper position limit of the knees in the controller [rad]: the URDF lets them hyperextend
#: to +0.40 rad, and without this bound the stance knees of a walk drifted to +0.39 (a leg
#: bent backwards against its limit, which then cut a swing's apex to 7 mm).
KNEE_LIMIT = -0.1
SPINE = ("torso_pitch", "torso_roll", "torso_yaw")
#: The robot's forward direction in the world (it faces −x), and its left (−y).
FORWARD = np.array([-1.0, 0.0])
LEFTWARD = np.array([0.0, -1.0])
UPPER_BODY = "chest"


def walking_configuration(model: RobotModel) -> np.ndarray:
    """The bent-knee standing posture with the soles on z = 0."""
    q = model.configuration(joints=WALKING_POSTURE, root=pin.SE3.Identity())
    model.update(q, np.zeros(model.nv))
    q[2] -= 0.5 * (model.frame_position("l_sole")[2] + model.frame_position("r_sole")[2])
    return q


@dataclass
class WalkFigures:
    """What a walk measured; distances [m], angles [rad], torques [N·m]."""

    goal_error: float = 0.0
    heading_error: float = 0.0
    pelvis_drop: float = 0.0
    stance_slide: float = 0.0
    apexes: list = field(default_factory=list)
    zmp_inside: float = 0.0
    zmp_worst_margin: float = math.inf
    torque_ratio: float = 0.0
    failures: int = 0
    pitch_rms: float = 0.0
    pitch_range: float = 0.0
    switch_jump: float = 0.0
    other_jump: float = 0.0
    steps: int = 0
    footsteps: int = 0
    runtime: float = 0.0


def run_walk(backend: str = "daqp", dt: float = 0.01, displacement=(0.0, 0.0), turn: float = 0.0,
             parameters: StepParameters | None = None, posture_weight: float = 1e-2,
             upper_body_tasks: bool = False, torque_rate_limit=None,
             settle: float = 1.0, knee_limit: float | None = KNEE_LIMIT,
             tolerance: float | None = None) -> WalkFigures:
    """Walk from standing by ``displacement`` (forward, leftward) [m] and ``turn`` [rad].

    Measures, every step after the world's: the root height (pelvis drop from standing),
    the horizontal slide of each sole while it stands, each swing's apex, the ZMP of the
    simulator's contact forces and its margin in the support polygon of the soles on the
    ground by the schedule (all four corners of each), the largest |τ|/τ_max of the QP
    solution (before the controller's clipping), the upper body's pitch about the robot's
    heading (relative to standing), and the largest per-step torque change at the steps
    where contacts switch and elsewhere. The walk runs ``settle`` [s] past the pattern's end.
    """
    model = RobotModel.icub()
    q0 = walking_configuration(model)
    model.update(q0, np.zeros(model.nv))
    walking = Walking(model, dt, parameters=parameters)
    tasks = [JointTask("posture", kp=10.0, weight=posture_weight), *walking.tasks]
    if upper_body_tasks:
        tasks.append(JointTask("spine", SPINE, kp=10.0, weight=1e-1))
        tasks.append(FrameTask("pelvis", "root_link", components=("z", "rx", "ry"), kp=10.0,
                               weight=1.0))
    contacts = [PointContact(name, name, mu=MU) for name in FOOT_POINTS]
    position_limits = None
    if knee_limit is not None:
        position_limits = {knee: (float(model.q_min[model.q_slice(knee)][0]), knee_limit)
                           for knee in ("l_knee", "r_knee")}
    lqp = LQPController(model, tasks, contacts, settings=settings(backend, tolerance), dt=dt,
                        torque_rate_limit=torque_rate_limit, position_limits=position_limits)
    controller = BehaviourController(lqp, [walking])

    from wbc.sim import Plane, Point, TorqueController, WeightController, World

    world = World(model, q=q0)
    world.add_controller(WeightController())
    world.add_controller(TorqueController(controller))
    floor = Plane("floor", "universe")
    world_contacts = [world.add_contact(Point(name, name), floor, mu=MU, name=name)
                      for name in FOOT_POINTS]

    poses = walking.sole_poses()
    start = 0.5 * (poses["left"].translation[:2] + poses["right"].translation[:2])
    heading0 = mean_heading(poses.values())
    c, s = math.cos(heading0), math.sin(heading0)
    goal = start + displacement[0] * np.array([c, s]) + displacement[1] * np.array([-s, c])
    pattern = walking.goto(goal, heading0 + turn if turn else None, t=0.0)
    chest0 = model.frame_placement(UPPER_BODY).rotation.copy()

    figures = WalkFigures(footsteps=len(pattern.footsteps))
    stance_origin: dict[str, np.ndarray] = {}
    apex = dict.fromkeys(walking.soles, 0.0)
    inside, pitches = [], []
    previous_torque = None
    clock = time.perf_counter()
    for _ in range(int(round((pattern.end_time + settle) / dt))):
        world.step(dt)
        model.update(world.q, world.v)
        figures.steps += 1
        figures.pelvis_drop = max(figures.pelvis_drop, q0[2] - world.q[2])
        for foot, sole in walking.soles.items():
            position = model.frame_position(sole)
            if walking.on_ground[foot]:
                origin = stance_origin.setdefault(foot, position[:2].copy())
                slide = float(np.linalg.norm(position[:2] - origin))
                figures.stance_slide = max(figures.stance_slide, slide)
                if apex[foot] > 0.0:
                    figures.apexes.append(apex[foot])
                    apex[foot] = 0.0
            else:
                stance_origin.pop(foot, None)
                apex[foot] = max(apex[foot], float(position[2]))
        loaded = [contact for contact in world_contacts if contact.normal_force > 1e-6]
        if loaded:
            zmp = zmp_from_point_forces([c.point for c in loaded], [c.force for c in loaded])
            corners = [model.frame_position(name) for foot, on in walking.on_ground.items() if on
                       for name in walking.sole_contacts[foot]]
            margin = float(SupportPolygon.from_points(np.array(corners)).signed_distance(zmp))
            inside.append(margin >= -5e-3)
            figures.zmp_worst_margin = min(figures.zmp_worst_margin, margin)
        else:
            inside.append(False)
        solution = lqp.solution
        if solution.success:
            full = lqp.formalism.name == "full"
            raw = lqp.layout.split(solution.qp.x)[2] if full else solution.torque
            ratio = float(np.max(np.abs(raw) / model.tau_max))
            figures.torque_ratio = max(figures.torque_ratio, ratio)
        if previous_torque is not None:
            jump = float(np.max(np.abs(solution.torque - previous_torque)))
            if walking.events and abs(walking.events[-1].time - solution.t) < 1e-9:
                figures.switch_jump = max(figures.switch_jump, jump)
            else:
                figures.other_jump = max(figures.other_jump, jump)
        previous_torque = solution.torque.copy()
        tilt = model.frame_placement(UPPER_BODY).rotation @ chest0.T @ np.array([0.0, 0.0, 1.0])
        heading = mean_heading(walking.sole_poses().values())
        forward_tilt = tilt[0] * math.cos(heading) + tilt[1] * math.sin(heading)
        pitches.append(math.atan2(forward_tilt, tilt[2]))
        if q0[2] - world.q[2] > 0.2:  # fallen: stop measuring
            break
    figures.runtime = time.perf_counter() - clock
    poses = walking.sole_poses()
    final = 0.5 * (poses["left"].translation[:2] + poses["right"].translation[:2])
    figures.goal_error = float(np.linalg.norm(final - goal))
    final_heading = heading0 + turn
    figures.heading_error = max(abs(math.remainder(yaw_of(p.rotation) - final_heading, 2 * math.pi))
                                for p in poses.values())
    figures.zmp_inside = float(np.mean(inside))
    figures.failures = lqp.failure_count
    pitch = np.array(pitches)
    figures.pitch_rms = float(np.sqrt(np.mean((pitch - pitch.mean()) ** 2)))
    figures.pitch_range = float(np.ptp(pitch))
    return figures


def check_walk(figures: WalkFigures, height: float = 0.01) -> None:
    """The acceptance criteria of a walk (thesis §3.1.2 and B.2.3 experiments)."""
    assert figures.failures == 0
    assert figures.goal_error < 0.03
    assert figures.heading_error < 0.05
    assert figures.pelvis_drop < 0.05
    assert figures.stance_slide < 5e-3
    assert len(figures.apexes) == figures.footsteps
    assert all(abs(apex - height) <= 3e-3 for apex in figures.apexes)
    assert figures.zmp_inside >= 0.99
    assert figures.torque_ratio <= 1.0 + 1e-6
