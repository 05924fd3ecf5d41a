"""The schema of an experiment file: robot, scene, simulator, controller, tasks, events.

An experiment is one YAML file (``configs/*.yaml``), validated here before anything is
built: unknown keys, wrong types, non-finite numbers and impossible values (negative
masses, durations, gains) raise a :class:`~wbc.exceptions.ConfigError` that names the
file, the key path (``tasks[2].kp``) and what was expected. Names that need the robot
model (joints, frames) are checked by :func:`wbc.scenarios.check_names` once it is loaded.

Times are in seconds, lengths in metres, angles in radians, masses in kilograms. The
thesis's anticipation horizons are h1 (velocity limits, Eq. 2.4), h2 (position limits,
Eq. 2.5) and h3 (obstacle avoidance, Eq. 2.7); a weight may move between two values
by the logarithmic law of Eq. 2.50.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Annotated, Any, Literal, Union

import yaml
from pydantic import (
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    Tag,
    ValidationError,
    model_validator,
)

from wbc.exceptions import ConfigError

Finite = Annotated[float, Field(allow_inf_nan=False)]
Positive = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]
Name = Annotated[str, Field(min_length=1, pattern=r"^[A-Za-z0-9_.\-]+$")]
Vec2 = Annotated[list[Finite], Field(min_length=2, max_length=2)]
Vec3 = Annotated[list[Finite], Field(min_length=3, max_length=3)]
Vec4 = Annotated[list[Finite], Field(min_length=4, max_length=4)]
Gain = Union[NonNegative, Annotated[list[NonNegative], Field(min_length=1)]]


class Section(BaseModel):
    """A part of the file: no unknown keys, no type coercion, no NaN or infinity."""

    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=True)


# --- robot and scene ---------------------------------------------------------------------


class Pose(Section):
    """A pose in the world: position [m] and roll-pitch-yaw [rad]."""

    position: Vec3 = [0.0, 0.0, 0.0]
    rpy: Vec3 = [0.0, 0.0, 0.0]


class Robot(Section):
    """The robot and its initial state.

    ``urdf``: ``icub`` (the bundled model) or a path relative to the experiment file.
    ``root``: initial root pose; None puts the frames of ``on_floor`` (default the soles)
    on the floor with the root upright. ``joints``: initial joint angles [rad] by name
    (others at zero).
    """

    urdf: str = "icub"
    floating_base: bool = True
    root: Pose | None = None
    on_floor: list[Name] = ["l_sole", "r_sole"]
    joints: dict[Name, Finite] = {}


class Geometry(Section):
    """What an object looks like and collides with: a box of edge lengths ``size``,
    a cylinder (``radius``, ``length`` along z) or a sphere (``radius``).

    ``frame``: one of the object's ``frames`` on which the geometry, and the mass, are
    centred (default: the body frame, at the joint): a door's panel beside its hinge.
    """

    kind: Literal["box", "cylinder", "sphere"] = "box"
    size: Annotated[list[Positive], Field(min_length=3, max_length=3)] | None = None
    radius: Positive | None = None
    length: Positive | None = None
    frame: Name | None = None

    @model_validator(mode="after")
    def _dimensions(self) -> Geometry:
        needed = {"box": ("size",), "cylinder": ("radius", "length"), "sphere": ("radius",)}
        for field in needed[self.kind]:
            if getattr(self, field) is None:
                raise ValueError(f"a {self.kind} needs '{field}'")
        return self


class Drive(Section):
    """A PD on an object's joint (Eq. 1.46) tracking ``offset + amplitude sin(2π t / period)``.

    ``gravity_compensation``: the drive also carries the weight on its joint (−g(q) on the
    joint's DoF), as the thesis's moving board does (§3.2); otherwise the PD alone holds it.
    """

    kp: NonNegative
    kd: NonNegative | None = None
    offset: Finite = 0.0
    amplitude: Finite = 0.0
    period: Positive = 1.0
    gravity_compensation: bool = False


class SceneObjectConfig(Section):
    """An object of the environment.

    ``joint``: ``fixed`` (welded to the world), ``free`` (a free body), ``revolute`` or
    ``prismatic`` about/along ``axis`` (in the object frame). ``pose`` places the joint;
    ``position`` is its initial joint coordinate. ``frames``: named frames on the body
    (handles, a knob, a seat top), poses in the body frame. A moving object needs a
    ``mass``; ``drive`` servos a revolute or prismatic joint.
    """

    name: Name
    joint: Literal["fixed", "free", "revolute", "prismatic"] = "fixed"
    geometry: Geometry
    mass: Positive | None = None
    pose: Pose = Pose()
    axis: Vec3 = [0.0, 0.0, 1.0]
    position: Finite = 0.0
    damping: NonNegative = 0.0
    drive: Drive | None = None
    frames: dict[Name, Pose] = {}
    rgba: Vec4 = [0.6, 0.45, 0.3, 1.0]

    @model_validator(mode="after")
    def _moving_objects(self) -> SceneObjectConfig:
        if self.joint != "fixed" and self.mass is None:
            raise ValueError(f"a {self.joint} object needs a positive 'mass'")
        if self.drive is not None and self.joint not in ("revolute", "prismatic"):
            raise ValueError("'drive' needs a revolute or prismatic joint")
        if self.joint in ("revolute", "prismatic") and not any(self.axis):
            raise ValueError("'axis' must not be zero")
        if self.geometry.frame is not None and self.geometry.frame not in self.frames:
            raise ValueError(f"geometry.frame {self.geometry.frame!r} must be one of the "
                             f"object's frames {sorted(self.frames)}")
        return self


class Floor(Section):
    height: Finite = 0.0
    rgba: Vec4 = [0.85, 0.85, 0.85, 1.0]


class Environment(Section):
    floor: Floor | None = Floor()
    objects: list[SceneObjectConfig] = []


# --- simulator ---------------------------------------------------------------------------


class SimContact(Section):
    """Soft-finger contacts (§1.2.4) of the points at ``frames`` with ``against``
    (``floor`` or an object's geometry). Each is named after its frame unless ``names``."""

    frames: Annotated[list[Name], Field(min_length=1)]
    against: Name = "floor"
    mu: NonNegative = 1.5
    names: list[Name] | None = None
    radius: Positive | None = None
    enabled: bool = True

    @model_validator(mode="after")
    def _names(self) -> SimContact:
        if self.names is not None and len(self.names) != len(self.frames):
            raise ValueError(f"'names' must have one name per frame ({len(self.frames)})")
        return self

    def contact_names(self) -> list[str]:
        return list(self.names or self.frames)


class SimClosure(Section):
    """A ball-and-socket joint between two frames, switched on by events when disabled."""

    name: Name
    frame: Name
    other_frame: Name = "universe"
    enabled: bool = True


class Simulation(Section):
    """The time-stepping simulator (§1.2): viscosity, Coriolis scheme, constraints."""

    viscosity: NonNegative = 0.0
    coriolis_scheme: Literal["implicit", "trapezoidal"] = "implicit"
    gauss_seidel_tolerance: Positive = 1e-6
    gauss_seidel_iterations: Annotated[int, Field(ge=1)] = 200
    joint_limits: bool = False
    contacts: list[SimContact] = []
    closures: list[SimClosure] = []


# --- controller --------------------------------------------------------------------------


class ControllerContact(Section):
    """Point contacts of the LQP (Eq. 2.8) at ``frames``, each named after its frame."""

    frames: Annotated[list[Name], Field(min_length=1)]
    mu: NonNegative = 1.5
    npan: Annotated[int, Field(ge=3)] = 8
    normal: Vec3 = [0.0, 0.0, 1.0]
    closed: bool = True


class ControllerClosure(Section):
    """A bilateral closure of the LQP (Eq. 2.10) between ``frame`` and ``other_frame``."""

    name: Name
    frame: Name
    other_frame: Name = "universe"
    kind: Literal["position", "pose"] = "position"
    closed: bool = True


class Avoidance(Section):
    """Keep ``frame`` (a sphere of ``radius``, a point if 0) ``margin`` away from object
    ``obstacle`` (Eq. 2.7).

    ``obstacle_acceleration``: ``model`` (as the controller's model predicts it) or
    ``zero`` (only its position and velocity are observed: a driven object, §3.3.2).
    """

    name: Name
    frame: Name
    radius: NonNegative = 0.0
    obstacle: Name
    margin: NonNegative = 0.002
    h3: Positive | None = None
    obstacle_acceleration: Literal["model", "zero"] = "model"


class Controller(Section):
    """The LQP controller (chapter 2).

    ``strategy``: weighted (Algorithm 6) or hierarchical (Algorithm 5); ``formalism``:
    ``full`` (X = [q̈ w τ]) or ``action`` (χ = [w τ], Eq. 2.17). ``tolerance`` maps onto
    the backend's own tolerances; None takes the project's default for the backend.
    ``avoid_obstacles``: false leaves the ``avoidance`` pairs out of the LQP (they are
    still measured and logged: the run without avoidance of Fig. 3.13).
    """

    strategy: Literal["weighted", "hierarchical"] = "weighted"
    formalism: Literal["full", "action"] = "full"
    backend: Name = "daqp"
    tolerance: Positive | None = None
    max_iterations: Annotated[int, Field(ge=1)] | None = None
    regularization: Positive | None = None
    joint_limits: bool = True
    h1: Positive | None = None
    h2: Positive | None = None
    velocity_limit: Positive | None = None
    position_limits: dict[Name, Vec2] = {}
    torque_rate_limit: Positive | None = None
    contacts: list[ControllerContact] = []
    closures: list[ControllerClosure] = []
    avoidance: list[Avoidance] = []
    avoid_obstacles: bool = True

    @model_validator(mode="after")
    def _position_limits(self) -> Controller:
        for joint, (low, high) in self.position_limits.items():
            if not low < high:
                raise ValueError(f"position_limits of {joint!r}: lower {low} must be below upper {high}")
        return self


# --- tasks -------------------------------------------------------------------------------


class WeightRamp(Section):
    """A weight moving from ``start_value`` to ``value`` over [``at``, ``at + duration``] (Eq. 2.50).

    The logarithmic law has no zero: a zero end of a transition stands for ω = 1e-9.
    """

    start_value: NonNegative
    value: NonNegative
    at: NonNegative = 0.0
    duration: Positive


Weight = Union[NonNegative, WeightRamp]


class TaskBase(Section):
    name: Name
    weight: Weight = 1.0
    level: Annotated[int, Field(ge=0)] = 0
    active: bool = True
    homogenization: Literal["identity", "inertia", "inverse_inertia"] = "identity"
    normalization: Literal["identity", "inverse_inertia"] = "identity"


class ServoTask(TaskBase):
    kp: Gain = 10.0
    kd: Gain | None = None


class JointTaskConfig(ServoTask):
    """Joint positions (Eq. 2.41): ``target`` by joint name [rad]; others keep the initial posture."""

    type: Literal["joint"]
    joints: list[Name] | None = None
    target: dict[Name, Finite] = {}


class FrameTarget(Section):
    """A frame goal: world ``position``/``rpy``, or offsets from the current pose if ``relative``,
    or offsets (world axes) from the pose of another ``frame`` (a handle to reach).

    ``duration``: reach it along a minimum-jerk path (default: a set-point).
    """

    position: Vec3 | None = None
    rpy: Vec3 | None = None
    relative: bool = False
    frame: Name | None = None
    duration: Positive | None = None


class FrameTaskConfig(ServoTask):
    """The pose, or some of ``x y z rx ry rz``, of ``frame``; no target holds the initial one."""

    type: Literal["frame"]
    frame: Name
    components: Union[Literal["pose", "position", "orientation"],
                      Annotated[list[Literal["x", "y", "z", "rx", "ry", "rz"]], Field(min_length=1)]] = "pose"
    target: FrameTarget | None = None


class CoMTarget(Section):
    """A CoM goal: world ``position`` (offset if ``relative``), or above the mean of the
    frames ``above`` (x, y; z from ``position`` or kept)."""

    position: Vec3 | None = None
    relative: bool = False
    above: list[Name] | None = None
    duration: Positive | None = None


class CoMTaskConfig(ServoTask):
    type: Literal["com"]
    components: Union[Literal["position"], Annotated[list[Literal["x", "y", "z"]], Field(min_length=1)]] = "position"
    target: CoMTarget | None = None


class ZMPReferenceConfig(Section):
    """A ZMP reference: constant at the standing CoM, or a sinusoid along ``axis`` (B.2.2)."""

    kind: Literal["constant", "sinusoid"] = "constant"
    amplitude: Finite = 0.0
    period: Positive = 1.0
    axis: Literal["x", "y"] = "y"
    start: NonNegative = 0.0


class ZMPPreviewTaskConfig(TaskBase):
    """The CoM (x, y) by ZMP preview control (Eq. 2.44)."""

    type: Literal["zmp_preview"]
    reference: ZMPReferenceConfig = ZMPReferenceConfig()
    horizon: Positive = 1.7
    jerk_weight: Positive = 1e-6


class ContactForceTaskConfig(TaskBase):
    """The force of contact ``contact`` towards ``target`` [N] (default zero)."""

    type: Literal["contact_force"]
    contact: Name
    target: Vec3 | None = None


class TorqueTaskConfig(TaskBase):
    """Joint torques towards ``target`` [N·m] (default zero): minimal effort."""

    type: Literal["torque"]
    joints: list[Name] | None = None
    target: dict[Name, Finite] = {}


TaskConfig = Annotated[
    Union[JointTaskConfig, FrameTaskConfig, CoMTaskConfig, ZMPPreviewTaskConfig,
          ContactForceTaskConfig, TorqueTaskConfig],
    Field(discriminator="type"),
]


# --- behaviours --------------------------------------------------------------------------


class WalkGoal(Section):
    """Where to walk, relative to the start: ``forward``/``leftward`` [m], ``turn`` [rad]."""

    forward: Finite = 0.0
    leftward: Finite = 0.0
    turn: Finite = 0.0


class StepConfig(Section):
    """Step parameters of the pattern generator (defaults: thesis §3.1.2)."""

    length: Positive = 0.08
    side: Positive = 0.05
    height: Positive = 0.01
    step_time: Positive = 0.8
    ratio: Annotated[float, Field(gt=0.0, lt=1.0)] = 0.7
    starting_foot: Literal["auto", "left", "right"] = "auto"
    lateral_length: Positive = 0.03
    turn: Positive = 0.3


class WalkingConfig(Section):
    """Walking by ZMP preview control and swing-foot tracking (§3.1.2, B.2.3).

    Its tasks are ``walk_com``, ``walk_<left sole>`` and ``walk_<right sole>``; the
    controller's contacts of each sole must be ``sole_contacts``. ``goal`` starts a walk
    at ``start`` (events may start others).
    """

    goal: WalkGoal | None = None
    start: NonNegative = 0.0
    steps: StepConfig = StepConfig()
    weight: NonNegative = 1.0
    horizon: Positive = 1.7
    jerk_weight: Positive = 1e-6
    foot_kp: Positive = 150.0
    #: h of the preview's pendulum [m]; default the CoM height above the soles at the start
    #: (give it when the robot starts seated and walks after standing up)
    com_height: Positive | None = None
    #: K_H and K_N of the walking tasks (§2.3.1.4-2.3.1.5)
    homogenization: Literal["identity", "inertia", "inverse_inertia"] = "identity"
    normalization: Literal["identity", "inverse_inertia"] = "identity"
    soles: dict[Literal["left", "right"], Name] = {"left": "l_sole", "right": "r_sole"}
    sole_contacts: dict[Literal["left", "right"], list[Name]] = {
        "left": ["lf1", "lf2", "lf3", "lf4"], "right": ["rf1", "rf2", "rf3", "rf4"]}


# --- events ------------------------------------------------------------------------------


class TimeTrigger(Section):
    time: NonNegative


class FlagTrigger(Section):
    flag: Name


class SupportTrigger(Section):
    """The CoM's floor projection is ``margin`` inside the polygon of ``com_inside`` frames."""

    com_inside: Annotated[list[Name], Field(min_length=3)]
    margin: Finite = 0.0


class TaskErrorTrigger(Section):
    task_error: Name
    below: Positive


class ContactForceTrigger(Section):
    """Every simulator contact in ``contact_force`` bears a normal force below ``below`` [N]."""

    contact_force: Annotated[list[Name], Field(min_length=1)]
    below: Positive


class DistanceTrigger(Section):
    """Frames ``distance`` = [a, b] closer than ``below`` [m]."""

    distance: Annotated[list[Name], Field(min_length=2, max_length=2)]
    below: Positive


def _keyed_union(*members: type[Section]):
    """A union told apart by the first key of each member (``{time: 1.0}``, ``{flag: x}``)."""
    keys = [next(iter(member.model_fields)) for member in members]

    def tag(value: Any) -> str | None:
        if isinstance(value, Mapping):
            return next((key for key in keys if key in value), None)
        return next((key for key in keys if isinstance(value, members[keys.index(key)])), None)

    expected = ", ".join(repr(k) for k in keys)
    return Annotated[
        Union[tuple(Annotated[member, Tag(key)] for member, key in zip(members, keys))],
        Discriminator(tag, custom_error_type="unknown_kind",
                      custom_error_message=f"expected a mapping with one of the keys {expected}"),
    ]


Trigger = _keyed_union(TimeTrigger, FlagTrigger, SupportTrigger, TaskErrorTrigger,
                       ContactForceTrigger, DistanceTrigger)


class WeightAction(Section):
    """Move task ``weight``'s ω to ``value`` over ``duration`` (Eq. 2.50; 0 = at once).

    A transition from or to a zero weight starts or ends at ω = 1e-9 (the law has no zero).
    """

    weight: Name
    value: NonNegative
    duration: NonNegative = 0.0


class LevelAction(Section):
    """Move task ``level`` to priority ``value`` of the hierarchical strategy (Algorithm 5,
    0 the highest), at once: priorities are integers, a task cannot move gradually."""

    level: Name
    value: Annotated[int, Field(ge=0)]


class GoalAction(Section):
    """A new target for task ``goal`` (same form as the task's ``target``)."""

    goal: Name
    target: dict[str, Any]


class ActivateAction(Section):
    activate: Name


class DeactivateAction(Section):
    deactivate: Name


class OpenAction(Section):
    """Open contacts/closures in the controller, in the simulator, or in both."""

    open: Annotated[list[Name], Field(min_length=1)]
    where: Literal["controller", "simulator", "both"] = "both"


class CloseAction(Section):
    """Close contacts/closures in the controller, in the simulator, or in both."""

    close: Annotated[list[Name], Field(min_length=1)]
    where: Literal["controller", "simulator", "both"] = "both"


class FlagAction(Section):
    """Raise flag ``set_flag`` after ``delay``."""

    set_flag: Name
    delay: NonNegative = 0.0


class ClearFlagAction(Section):
    clear_flag: Name


class WalkAction(Section):
    walk: WalkGoal


Action = _keyed_union(WeightAction, GoalAction, ActivateAction, DeactivateAction, OpenAction,
                      CloseAction, FlagAction, ClearFlagAction, WalkAction, LevelAction)


class Event(Section):
    """When ``when`` holds (and ``after`` has fired, ``delay`` earlier), do ``do`` once."""

    name: Name
    when: Trigger
    after: Name | None = None
    delay: NonNegative = 0.0
    do: Annotated[list[Action], Field(min_length=1)]


# --- decision engine ---------------------------------------------------------------------


class DecisionConfig(Section):
    """The decision engine (chapter 4) driving the task weights from a ``rules`` file
    (:mod:`wbc.decision.config`; path relative to the experiment file).

    ``mission``: constant fuzzy percepts (``GetBox: 1``); ``chair``, ``box``: objects the
    percepts measure; ``grasp``: {hand frame: box frame} pairs of ``dHandBox``; ``feet``:
    the support points; ``seat_points``: the buttock frames.
    """

    rules: str
    mission: dict[Name, Annotated[float, Field(ge=0.0, le=1.0)]] = {}
    chair: Name | None = None
    box: Name | None = None
    grasp: dict[Name, Name] = {}
    feet: Annotated[list[Name], Field(min_length=3)] = ["lf1", "lf2", "lf3", "lf4",
                                                         "rf1", "rf2", "rf3", "rf4"]
    seat_points: list[Name] = ["l_gluteal", "r_gluteal"]


# --- outputs and the file ----------------------------------------------------------------




class Bound(Section):
    min: Finite | None = None
    max: Finite | None = None


class Outputs(Section):
    """What a run writes: the HDF5 log (with ``frames``' poses), the plots of
    :data:`wbc.plots.PLOTS` (None: every kind the log has data for), and the metric sets
    of :mod:`wbc.scenarios.metric_sets` measured besides ``base``."""

    log: bool = True
    frames: list[Name] = []
    plots: list[Name] | None = None
    metrics: list[Name] = []


class ExperimentConfig(Section):
    """One experiment (module docstring). ``expect`` bounds metrics for a pass/fail verdict."""

    name: Name
    description: str = ""
    duration: Positive
    dt: Positive = 0.01
    robot: Robot = Robot()
    environment: Environment = Environment()
    simulation: Simulation = Simulation()
    controller: Controller = Controller()
    tasks: list[TaskConfig] = []
    walking: WalkingConfig | None = None
    events: list[Event] = []
    decision: DecisionConfig | None = None
    outputs: Outputs = Outputs()
    expect: dict[Name, Bound] = {}

    @model_validator(mode="after")
    def _consistent(self) -> ExperimentConfig:
        if self.dt > self.duration:
            raise ValueError(f"dt ({self.dt} s) must not exceed the duration ({self.duration} s)")
        _unique("tasks", [t.name for t in self.tasks])
        _unique("environment.objects", [o.name for o in self.environment.objects])
        _unique("events", [e.name for e in self.events])
        contacts = [n for c in self.controller.contacts for n in c.frames]
        _unique("controller contacts and closures",
                contacts + [c.name for c in self.controller.closures])
        _unique("simulation contacts and closures",
                [n for c in self.simulation.contacts for n in c.contact_names()]
                + [c.name for c in self.simulation.closures])
        return self


def _unique(where: str, names: list[str]) -> None:
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise ValueError(f"{where}: names must be unique, repeated: {repeated}")


# --- loading -----------------------------------------------------------------------------


def _key_path(location: tuple) -> str:
    """``('tasks', 2, 'frame', 'kp')`` → ``tasks[2].kp`` (union member names dropped)."""
    parts: list[str] = []
    union_member = False
    for item in location:
        if isinstance(item, int):
            parts.append(f"[{item}]")
        elif union_member or item[:1].isupper() or "[" in item or "-" in item:
            union_member = False  # the name pydantic gives a union member, not a key
        else:
            parts.append(("." if parts else "") + item)
            union_member = item in _UNION_KEYS
    return "".join(parts) or "(top level)"


#: Keys whose value is a tagged union: pydantic adds the member's tag to the location.
_UNION_KEYS = {"tasks", "when", "do"}


def _explain(error: ValidationError, source: str) -> ConfigError:
    lines: list[str] = []
    seen: set[str] = set()
    for item in error.errors(include_url=False):
        got = item.get("input")
        shown = (f"keys {sorted(map(str, got))}" if isinstance(got, Mapping)
                 else json.dumps(got, default=str)[:80])
        path = _key_path(item["loc"])
        if path not in seen:  # the first complaint per key: union members repeat it
            seen.add(path)
            lines.append(f"{source}: {path}: {item['msg']} (got {shown})")
    unique = lines
    return ConfigError("invalid experiment config:\n  " + "\n  ".join(unique[:8])
                       + (f"\n  … and {len(unique) - 8} more" if len(unique) > 8 else ""))


def parse_config(data: Any, source: str = "<config>") -> ExperimentConfig:
    """Validate a mapping (a parsed YAML document) into an :class:`ExperimentConfig`."""
    if not isinstance(data, Mapping):
        raise ConfigError(f"{source}: an experiment config must be a mapping, got {type(data).__name__}")
    try:
        return ExperimentConfig.model_validate(dict(data))
    except ValidationError as error:
        raise _explain(error, source) from None


def load_config(path: str | Path, overrides: Mapping[str, Any] | None = None) -> ExperimentConfig:
    """Read and validate the experiment file ``path``.

    ``overrides``: {dotted key: value} applied to the document before validation,
    e.g. ``{"controller.backend": "clarabel", "duration": 1.0}``.
    """
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as error:
        raise ConfigError(f"{path}: cannot read the experiment file ({error.strerror})") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as error:
        raise ConfigError(f"{path}: not valid YAML: {error}") from None
    if isinstance(data, dict):
        for key, value in (overrides or {}).items():
            _override(data, key, value)
    return parse_config(data, str(path))


def _override(data: dict, dotted: str, value: Any) -> None:
    """Set ``dotted`` to ``value``: parts are mapping keys, or in a list the element of that
    ``name`` (``environment.objects.box.mass``), or an index (``tasks.0.kp``)."""
    *parents, last = dotted.split(".")
    node = data
    for part in parents:
        if isinstance(node, list):
            node = _list_element(node, part, dotted)
        else:
            node = node.setdefault(part, {})
        if not isinstance(node, dict | list):
            raise ConfigError(f"cannot override {dotted!r}: {part!r} is not a mapping or a list")
    if isinstance(node, list):
        raise ConfigError(f"cannot override {dotted!r}: {last!r} would replace a list element")
    node[last] = value


def _list_element(items: list, part: str, dotted: str) -> Any:
    named = [item for item in items if isinstance(item, dict) and item.get("name") == part]
    if named:
        return named[0]
    if part.lstrip("-").isdigit() and -len(items) <= int(part) < len(items):
        return items[int(part)]
    names = [item["name"] for item in items if isinstance(item, dict) and "name" in item]
    raise ConfigError(f"cannot override {dotted!r}: no element {part!r} in the list "
                      f"(names: {', '.join(names) or 'none'}; indices 0 to {len(items) - 1})")


def config_source(config: ExperimentConfig) -> str:
    """The resolved config as JSON (every default filled in), as stored in a run's log."""
    return config.model_dump_json()
