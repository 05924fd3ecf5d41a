"""Walking pattern generator (§3.1.2, appendix B.2.3): footsteps, supports, ZMP reference.

From the two sole poses and a goal (``goto`` a 2-D mid-feet position, optionally a final
heading), the path of the mid-feet pose (x, y, θ) is cut into N equal increments, N the
smallest count keeping every increment within the step length (along the heading), the
lateral step and the turn per step. Footstep k (k = 1..N) puts the feet alternately on
increment k, each sole ``side`` to its side of the path; a last step brings the other foot
beside it, so the walk ends on both feet around the goal. Forward, backward, sideways and
turning walks come out of the same rule.

Timing: an initial double support, then per step a single support of ``ratio × step_time``
(the swing) and a double support of the rest; the last double support is ``final_double_support``.
The ZMP reference (Kajita 2003) stays at the stance sole's centre in single support and moves
across to the next stance sole in double support along a quintic (zero rate and curvature at
both ends); it starts and ends at the mid-feet point. Sole centres are the sole frames'
origins (on the iCub, the centre of the four contact points).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from wbc.exceptions import ConfigError, DimensionError
from wbc.tasks.swing_trajectory import TIME_TOLERANCE, FootPath, SwingFootTrajectory

FEET: tuple[str, ...] = ("left", "right")
STARTING_FEET: tuple[str, ...] = ("auto", *FEET)
#: Side of each foot along the sole's y axis (y points to the robot's left).
_SIDE_SIGN = {"left": 1.0, "right": -1.0}


def yaw_of(rotation: np.ndarray) -> float:
    """Heading θ [rad] of a rotation: the yaw of its x axis in the horizontal plane."""
    return math.atan2(rotation[1, 0], rotation[0, 0])


def mean_heading(poses) -> float:
    """Circular mean of the headings of ``poses`` (``pin.SE3``) [rad]."""
    yaws = [yaw_of(pose.rotation) for pose in poses]
    return math.atan2(sum(map(math.sin, yaws)), sum(map(math.cos, yaws)))


def _wrap(angle: float) -> float:
    return math.atan2(math.sin(angle), math.cos(angle))


def _flat_pose(x: float, y: float, heading: float, z: float = 0.0) -> pin.SE3:
    return pin.SE3(pin.utils.rpyToMatrix(0.0, 0.0, heading), np.array([x, y, z]))


def _positive(name: str, value: float) -> float:
    value = float(value)
    if not (math.isfinite(value) and value > 0.0):
        raise ConfigError(f"step parameter {name} must be positive and finite, got {value}")
    return value


@dataclass(frozen=True)
class StepParameters:
    """Step parameters of the pattern (defaults: thesis §3.1.2).

    Attributes:
        length: largest displacement between successive footsteps along the heading [m].
        side: lateral offset of each sole from the mid-feet path [m].
        height: apex of the swing above the ground [m].
        step_time: duration of one step, single + double support [s].
        ratio: single-support share of ``step_time`` [-], in (0, 1).
        starting_foot: ``"left"``, ``"right"`` or ``"auto"`` (the foot on the side of the
            lateral motion or turn, else the left one).
        lateral_length: largest lateral displacement of the path per step [m].
        turn: largest heading change per step [rad].
        initial_double_support: time on both feet before the first lift-off [s].
        final_double_support: time for the ZMP to return to the mid-feet point [s].
    """

    length: float = 0.08
    side: float = 0.05
    height: float = 0.01
    step_time: float = 0.8
    ratio: float = 0.7
    starting_foot: str = "auto"
    lateral_length: float = 0.03
    turn: float = 0.2
    initial_double_support: float = 1.0
    final_double_support: float = 1.0

    def __post_init__(self) -> None:
        for name in ("length", "side", "step_time", "lateral_length", "turn",
                     "initial_double_support", "final_double_support"):
            _positive(name, getattr(self, name))
        if not (math.isfinite(self.height) and self.height >= 0.0):
            raise ConfigError(
                f"step parameter height must be finite and non-negative, got {self.height}")
        if not 0.0 < self.ratio < 1.0:
            raise ConfigError(
                f"step parameter ratio (single/step time) must be in (0, 1), got {self.ratio}")
        if self.starting_foot not in STARTING_FEET:
            raise ConfigError(
                f"starting_foot must be one of {STARTING_FEET}, got {self.starting_foot!r}")

    @property
    def single_support_time(self) -> float:
        return self.ratio * self.step_time

    @property
    def double_support_time(self) -> float:
        return (1.0 - self.ratio) * self.step_time


@dataclass(frozen=True)
class Footstep:
    """Where a foot lands: ``foot`` (``"left"``/``"right"``), sole pose, touch-down time [s]."""

    foot: str
    pose: pin.SE3
    time: float


@dataclass(frozen=True)
class SupportPhase:
    """A phase of the support schedule, [start, end) [s].

    ``stance`` is the foot carrying the robot in single support (None in double support),
    ``swing`` the foot in the air; the ZMP reference goes from ``zmp_start`` to ``zmp_end``
    (2,) [m].
    """

    start: float
    end: float
    stance: str | None
    swing: str | None
    zmp_start: np.ndarray
    zmp_end: np.ndarray

    @property
    def is_single_support(self) -> bool:
        return self.swing is not None


class FootstepZMPReference:
    """The ZMP reference through the supports: a ``ZMPReference`` (``window(t, n, dt)``).

    Constant before the first phase and after the last one.
    """

    def __init__(self, phases: list[SupportPhase]) -> None:
        if not phases:
            raise ConfigError("a ZMP reference needs at least one support phase")
        self.phases = tuple(phases)
        self._starts = np.array([phase.start for phase in phases])
        self._durations = np.array([phase.end - phase.start for phase in phases])
        self._from = np.array([phase.zmp_start for phase in phases])
        self._delta = np.array([phase.zmp_end - phase.zmp_start for phase in phases])

    def window(self, t: float, n: int, dt: float) -> np.ndarray:
        """ZMP reference at t + dt, t + 2 dt, …, t + n dt [m], shape (n, 2)."""
        return self.sample(t + dt * np.arange(1, int(n) + 1))

    def sample(self, times: np.ndarray) -> np.ndarray:
        """ZMP reference at each of ``times`` [s], shape (len(times), 2)."""
        times = np.asarray(times, dtype=float).reshape(-1)
        index = np.searchsorted(self._starts, times, side="right") - 1
        index = np.clip(index, 0, len(self.phases) - 1)
        tau = np.clip((times - self._starts[index]) / self._durations[index], 0.0, 1.0)
        shape = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
        return self._from[index] + shape[:, None] * self._delta[index]

    def __call__(self, t: float) -> np.ndarray:
        """ZMP reference at ``t`` [m], shape (2,)."""
        return self.sample(np.array([t]))[0]


class WalkingPattern:
    """Footsteps, support schedule, ZMP reference and swing trajectories of one walk.

    Build it with :meth:`goto`. Attributes: ``footsteps`` (list of :class:`Footstep`),
    ``phases`` (list of :class:`SupportPhase`), ``zmp_reference``
    (:class:`FootstepZMPReference`), ``foot_paths`` ({foot: :class:`FootPath`}),
    ``parameters``, ``start_time``, ``end_time`` [s].
    """

    def __init__(self, initial_poses: dict[str, pin.SE3], footsteps: list[Footstep],
                 parameters: StepParameters, start_time: float) -> None:
        self.initial_poses = {foot: pin.SE3(initial_poses[foot]) for foot in FEET}
        self.footsteps = list(footsteps)
        self.parameters = parameters
        self.start_time = float(start_time)
        self.phases, swings = self._schedule()
        self.end_time = self.phases[-1].end
        self.zmp_reference = FootstepZMPReference(self.phases)
        self.foot_paths = {foot: FootPath(self.initial_poses[foot], swings[foot]) for foot in FEET}

    # --- planning ------------------------------------------------------------------------

    @classmethod
    def goto(cls, left_sole: pin.SE3, right_sole: pin.SE3, goal, heading: float | None = None,
             parameters: StepParameters | None = None, start_time: float = 0.0) -> WalkingPattern:
        """Walk so that the mid-feet point ends at ``goal`` (2,) [m] (world), heading ``heading``.

        Args:
            left_sole, right_sole: current world poses of the soles.
            goal: final mid-feet point (x, y) in the world [m].
            heading: final yaw of the soles' x axes [rad]; None keeps the current heading.
            parameters: :class:`StepParameters` (defaults of §3.1.2).
            start_time: when the initial double support begins [s].
        """
        parameters = parameters or StepParameters()
        goal = np.asarray(goal, dtype=float).reshape(-1)
        if goal.shape != (2,) or not np.all(np.isfinite(goal)):
            raise DimensionError(f"goto goal must be a finite (x, y) [m], got {goal}")
        poses = {"left": pin.SE3(left_sole), "right": pin.SE3(right_sole)}
        start = 0.5 * (poses["left"].translation[:2] + poses["right"].translation[:2])
        headings = [yaw_of(pose.rotation) for pose in poses.values()]
        start_heading = headings[0] + 0.5 * _wrap(headings[1] - headings[0])
        final_heading = start_heading if heading is None else float(heading)
        turn = _wrap(final_heading - start_heading)
        forward = np.array([math.cos(start_heading), math.sin(start_heading)])
        leftward = np.array([-forward[1], forward[0]])
        displacement = goal - start
        along, across = float(displacement @ forward), float(displacement @ leftward)
        eps = 1e-9
        count = max(math.ceil(abs(along) / parameters.length - eps),
                    math.ceil(abs(across) / parameters.lateral_length - eps),
                    math.ceil(abs(turn) / parameters.turn - eps), 0)
        first = parameters.starting_foot
        if first == "auto":
            lateral = across / parameters.lateral_length + turn / parameters.turn
            first = "right" if lateral < -eps else "left"
        ground = {foot: float(poses[foot].translation[2]) for foot in FEET}
        single, double = parameters.single_support_time, parameters.double_support_time
        time = float(start_time) + parameters.initial_double_support
        footsteps: list[Footstep] = []
        foot = first
        for k in range(1, count + 1):
            footsteps.append(cls._footstep(foot, start + k / count * displacement,
                                           start_heading + k / count * turn, parameters.side,
                                           ground[foot], time + single))
            time += single + double
            foot = _other(foot)
        if count:
            footsteps.append(cls._footstep(foot, goal, start_heading + turn, parameters.side,
                                           ground[foot], time + single))
        return cls(poses, footsteps, parameters, start_time)

    @staticmethod
    def _footstep(foot: str, centre: np.ndarray, heading: float, side: float, z: float,
                  time: float) -> Footstep:
        offset = _SIDE_SIGN[foot] * side * np.array([-math.sin(heading), math.cos(heading)])
        x, y = centre + offset
        return Footstep(foot, _flat_pose(x, y, heading, z), time)

    # --- schedule ------------------------------------------------------------------------

    def _schedule(self) -> tuple[list[SupportPhase], dict[str, list[SwingFootTrajectory]]]:
        """Support phases and swings in time order (see the module docstring)."""
        p = self.parameters
        poses = dict(self.initial_poses)
        single, double = p.single_support_time, p.double_support_time
        mid_feet = 0.5 * (poses["left"].translation[:2] + poses["right"].translation[:2])
        swings: dict[str, list[SwingFootTrajectory]] = {foot: [] for foot in FEET}
        phases: list[SupportPhase] = []
        time, zmp = self.start_time, mid_feet
        for index, step in enumerate(self.footsteps):
            stance = _other(step.foot)
            stance_centre = poses[stance].translation[:2].copy()
            first_double = p.initial_double_support if index == 0 else double
            phases.append(SupportPhase(time, time + first_double, None, None, zmp, stance_centre))
            time += first_double
            swings[step.foot].append(
                SwingFootTrajectory(poses[step.foot], step.pose, time, single, p.height))
            phases.append(
                SupportPhase(time, time + single, stance, step.foot, stance_centre, stance_centre))
            time += single
            poses[step.foot] = step.pose
            zmp = stance_centre
        final = 0.5 * (poses["left"].translation[:2] + poses["right"].translation[:2])
        phases.append(SupportPhase(time, time + p.final_double_support, None, None, zmp, final))
        return phases, swings

    # --- queries -------------------------------------------------------------------------

    def phase_at(self, t: float) -> SupportPhase:
        """The support phase at ``t`` [s] (the first before the start, the last after the end)."""
        for phase in self.phases:
            if t < phase.end - TIME_TOLERANCE:
                return phase
        return self.phases[-1]

    def feet_on_ground(self, t: float) -> dict[str, bool]:
        """{foot: whether it carries weight at t} (False only for the foot in its swing)."""
        return {foot: self.foot_paths[foot].swing_at(t) is None for foot in FEET}

    @property
    def final_poses(self) -> dict[str, pin.SE3]:
        """Sole poses at the end of the walk."""
        poses = dict(self.initial_poses)
        for step in self.footsteps:
            poses[step.foot] = step.pose
        return poses

    @property
    def final_mid_feet(self) -> np.ndarray:
        """Mid-feet point (x, y) [m] at the end of the walk."""
        poses = self.final_poses
        return 0.5 * (poses["left"].translation[:2] + poses["right"].translation[:2])


def _other(foot: str) -> str:
    return "right" if foot == "left" else "left"
