"""A robot (and its scene objects) over Pinocchio, with a per-step cache.

The Pinocchio model is constant after construction; :meth:`RobotModel.update`
runs one ``computeAllTerms`` pass for a state (q, v) and every query then reads
from the cache (Jacobians, drifts, CoM quantities, M⁻¹ and the Coriolis matrix are
computed on first use and kept until the next update).

Conventions (Pinocchio's): spatial vectors are ``[linear; angular]``; the free flyer
is ``[x y z qx qy qz qw]``; the equation of motion reads

    M(q) q̈ + n(q, q̇) = Sᵀ τ + Σ_k J_kᵀ w_k,   n = N(q, q̇) q̇ − g(q)      (Eq. 1.39)

with N the Coriolis matrix and g the *generalized gravity force* on the right-hand
side, as in the thesis (Pinocchio's ``g`` has the opposite sign).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Literal

import numpy as np
import pinocchio as pin

from wbc.exceptions import DimensionError, NonFiniteError, UnknownNameError
from wbc.model.resources import icub_urdf
from wbc.model.scene_objects import SceneObject, append_object

ReferenceFrame = Literal["local_world_aligned", "local", "world"]

_REFERENCE_FRAMES = {
    "local_world_aligned": pin.ReferenceFrame.LOCAL_WORLD_ALIGNED,
    "local": pin.ReferenceFrame.LOCAL,
    "world": pin.ReferenceFrame.WORLD,
}


def check_vector(name: str, value: np.ndarray, size: int) -> np.ndarray:
    """Return ``value`` as a float vector of ``size``, or raise naming ``name``."""
    array = np.asarray(value, dtype=float)
    if array.shape != (size,):
        raise DimensionError(f"{name} must have shape ({size},), got {array.shape}")
    if not np.isfinite(array).all():
        bad = np.flatnonzero(~np.isfinite(array)).tolist()
        raise NonFiniteError(f"{name} has non-finite entries at indices {bad}")
    return array


class RobotModel:
    """Kinematics and dynamics of a robot and its scene objects.

    Args:
        model: a Pinocchio model of the robot (copied; never mutated afterwards).
        actuated_joints: names of the joints driven by motors; default: every
            one-DoF joint of ``model`` (the free flyer and the objects are not actuated).
        objects: scene objects to append to the model (boxes, doors, tables, ...).
        urdf_path: description the model was built from, if any (for meshes).
        gravity: gravity acceleration in the world [m/s²] (default z-up, −9.81).
    """

    def __init__(
        self,
        model: pin.Model,
        *,
        actuated_joints: Sequence[str] | None = None,
        objects: Iterable[SceneObject] = (),
        urdf_path: str | Path | None = None,
        gravity: Sequence[float] = (0.0, 0.0, -9.81),
    ) -> None:
        model = pin.Model(model)
        model.gravity = pin.Motion(check_vector("gravity", gravity, 3), np.zeros(3))
        robot_joints = list(model.names[1:])
        if actuated_joints is None:
            actuated_joints = [n for n in robot_joints if model.joints[model.getJointId(n)].nv == 1]
        self.objects: tuple[SceneObject, ...] = tuple(objects)
        for obj in self.objects:
            append_object(model, obj)
        self.model = model
        self.data = model.createData()
        self.urdf_path = Path(urdf_path) if urdf_path is not None else None
        self.robot_joint_names: tuple[str, ...] = tuple(robot_joints)
        self.joint_names: tuple[str, ...] = tuple(model.names[1:])
        self._frame_ids = self._unique_frame_ids(model)
        self.frame_names: tuple[str, ...] = tuple(self._frame_ids)

        for name in actuated_joints:
            if name not in robot_joints:
                raise UnknownNameError("joint", name, robot_joints)
        self.actuated_joint_names: tuple[str, ...] = tuple(actuated_joints)
        self.actuated_dofs = np.concatenate(
            [np.arange(*self._v_range(n)) for n in self.actuated_joint_names]
        ).astype(int) if self.actuated_joint_names else np.zeros(0, dtype=int)
        self.selection = np.zeros((len(self.actuated_dofs), model.nv))
        self.selection[np.arange(len(self.actuated_dofs)), self.actuated_dofs] = 1.0

        self.q_min, self.q_max = self._position_limits()
        self.v_max = self._limit_or_inf(model.velocityLimit)
        self.tau_max = self._limit_or_inf(model.effortLimit)[self.actuated_dofs]
        self.total_mass = float(pin.computeTotalMass(model))
        self._q = pin.neutral(model)
        self._v = np.zeros(model.nv)
        self._zero_a = np.zeros(model.nv)
        self._cache: dict = {}
        self._updated = False
        # scratch data for the computations that must not overwrite ``data`` (kept across updates)
        self._coriolis_data = model.createData()
        self._com_drift_data = model.createData()
        self._inverse_data = model.createData()
        lower = np.tril_indices(model.nv, -1)
        self._lower_entries = np.ravel_multi_index(lower, (model.nv, model.nv))
        self._mirrored_entries = np.ravel_multi_index(lower[::-1], (model.nv, model.nv))

    # --- construction ------------------------------------------------------------------

    @classmethod
    def from_urdf(
        cls,
        path: str | Path,
        *,
        floating_base: bool = True,
        actuated_joints: Sequence[str] | None = None,
        objects: Iterable[SceneObject] = (),
        gravity: Sequence[float] = (0.0, 0.0, -9.81),
    ) -> RobotModel:
        """Load a URDF, with a free-flyer root joint (``root_joint``) or a fixed base."""
        path = Path(path)
        if not path.is_file():
            from wbc.exceptions import ResourceNotFound

            raise ResourceNotFound(f"URDF file not found: {path}")
        if floating_base:
            model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
        else:
            model = pin.buildModelFromUrdf(str(path))
        return cls(
            model, actuated_joints=actuated_joints, objects=objects, urdf_path=path, gravity=gravity
        )

    @classmethod
    def icub(cls, *, objects: Iterable[SceneObject] = (), floating_base: bool = True) -> RobotModel:
        """The project's 32-joint iCub (``robots/icub.urdf``) with a free-flyer root."""
        return cls.from_urdf(icub_urdf(), floating_base=floating_base, objects=objects)

    @staticmethod
    def _unique_frame_ids(model: pin.Model) -> dict[str, int]:
        """Frame name -> id; a name shared by a joint frame and a body frame maps to the body."""
        ids: dict[str, int] = {}
        for index, frame in enumerate(model.frames):
            if frame.name == "universe":
                continue
            if frame.name not in ids or frame.type == pin.FrameType.BODY:
                ids[frame.name] = index
        return ids

    def _limit_or_inf(self, limits: np.ndarray) -> np.ndarray:
        """Per-DoF limits with the free-flyer and object DoF (no limit) set to +inf."""
        out = np.array(limits, dtype=float)
        unlimited = np.ones(self.model.nv, dtype=bool)
        unlimited[self.actuated_dofs] = False
        out[unlimited] = np.inf
        return out

    def _position_limits(self) -> tuple[np.ndarray, np.ndarray]:
        lower = np.full(self.model.nq, -np.inf)
        upper = np.full(self.model.nq, np.inf)
        for name in self.actuated_joint_names:
            start, stop = self._q_range(name)
            lower[start:stop] = self.model.lowerPositionLimit[start:stop]
            upper[start:stop] = self.model.upperPositionLimit[start:stop]
        return lower, upper

    # --- names and indices -------------------------------------------------------------

    @property
    def nq(self) -> int:
        return self.model.nq

    @property
    def nv(self) -> int:
        return self.model.nv

    @property
    def na(self) -> int:
        """Number of actuated DoF (rows of the selection matrix S)."""
        return len(self.actuated_dofs)

    @property
    def has_free_flyer(self) -> bool:
        return self.model.nq > 1 and self.model.joints[1].shortname() == "JointModelFreeFlyer"

    def joint_id(self, name: str) -> int:
        if name not in self.joint_names:
            raise UnknownNameError("joint", name, self.joint_names)
        return self.model.getJointId(name)

    def _q_range(self, name: str) -> tuple[int, int]:
        joint = self.model.joints[self.joint_id(name)]
        return joint.idx_q, joint.idx_q + joint.nq

    def _v_range(self, name: str) -> tuple[int, int]:
        joint = self.model.joints[self.joint_id(name)]
        return joint.idx_v, joint.idx_v + joint.nv

    def q_slice(self, name: str) -> slice:
        """Slice of joint ``name`` in the configuration vector q."""
        return slice(*self._q_range(name))

    def v_slice(self, name: str) -> slice:
        """Slice of joint ``name`` in the velocity vector q̇ (and in q̈, τ over nv)."""
        return slice(*self._v_range(name))

    def dof_indices(self, joints: Iterable[str]) -> np.ndarray:
        """Velocity indices of the DoF of ``joints``, in the order given."""
        return np.concatenate([np.arange(*self._v_range(n)) for n in joints]).astype(int)

    def actuated_index(self, name: str) -> int:
        """Row of actuated joint ``name`` in τ and S."""
        if name not in self.actuated_joint_names:
            raise UnknownNameError("actuated joint", name, self.actuated_joint_names)
        return self.actuated_joint_names.index(name)

    def frame_id(self, name: str) -> int:
        try:
            return self._frame_ids[name]
        except KeyError:
            raise UnknownNameError("frame", name, self.frame_names) from None

    def has_frame(self, name: str) -> bool:
        return name in self._frame_ids

    # --- configurations ----------------------------------------------------------------

    def neutral(self) -> np.ndarray:
        """Neutral configuration (zero joint angles, root at the origin)."""
        return pin.neutral(self.model)

    def configuration(
        self,
        joints: dict[str, float] | None = None,
        root: pin.SE3 | None = None,
        base: np.ndarray | None = None,
    ) -> np.ndarray:
        """Configuration q from joint angles by name, the root pose and a base q.

        Args:
            joints: one-DoF joint name -> position [rad or m]; others keep ``base``.
            root: free-flyer placement of the root in the world.
            base: configuration to start from (default: neutral).
        """
        q = self.neutral() if base is None else check_vector("base configuration", base, self.nq).copy()
        for name, value in (joints or {}).items():
            start, stop = self._q_range(name)
            if stop - start != 1:
                raise DimensionError(f"joint {name!r} has {stop - start} coordinates, not 1")
            q[start] = float(value)
        if root is not None:
            if not self.has_free_flyer:
                raise DimensionError("root pose given but the model has a fixed base")
            q[:7] = pin.SE3ToXYZQUAT(root)
        return q

    def integrate(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """q ⊕ v on the configuration Lie group (exponential map for the free flyer)."""
        return pin.integrate(self.model, q, v)

    def difference(self, q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
        """Tangent vector v with q0 ⊕ v = q1."""
        return pin.difference(self.model, q0, q1)

    # --- per-step update ---------------------------------------------------------------

    def update(self, q: np.ndarray, v: np.ndarray) -> None:
        """Compute kinematics and dynamics for state (q, v); queries then read the cache.

        Calling it again with the same state is free.
        """
        q = check_vector("q", q, self.nq)
        v = check_vector("v", v, self.nv)
        if self._updated and (q == self._q).all() and (v == self._v).all():
            return  # same state: the simulator and a controller sharing this model pay once
        self._q = q.copy()
        self._v = v.copy()
        pin.computeAllTerms(self.model, self.data, self._q, self._v)
        pin.updateFramePlacements(self.model, self.data)
        self._cache.clear()
        self._updated = True

    def _require_update(self) -> None:
        if not self._updated:
            raise RuntimeError("RobotModel.update(q, v) must be called before querying the model")

    @property
    def q(self) -> np.ndarray:
        """Configuration of the last update (copy)."""
        return self._q.copy()

    @property
    def v(self) -> np.ndarray:
        """Velocity of the last update (copy)."""
        return self._v.copy()

    def _cached(self, key, compute):
        self._require_update()
        try:
            return self._cache[key]
        except KeyError:
            value = self._cache[key] = compute()
            return value

    # --- frames ------------------------------------------------------------------------

    def frame_placement(self, name: str) -> pin.SE3:
        """Pose of frame ``name`` in the world."""
        self._require_update()
        return pin.SE3(self.data.oMf[self.frame_id(name)])

    def frame_position(self, name: str) -> np.ndarray:
        """Position of frame ``name`` in the world [m], shape (3,)."""
        self._require_update()
        return self.data.oMf[self.frame_id(name)].translation.copy()

    def frame_jacobian(self, name: str, frame: ReferenceFrame = "local_world_aligned") -> np.ndarray:
        """Jacobian J of frame ``name``: its velocity [v; ω] = J q̇, shape (6, nv)."""
        reference = _REFERENCE_FRAMES[frame]
        fid = self.frame_id(name)
        return self._cached(
            ("J", fid, frame), lambda: pin.getFrameJacobian(self.model, self.data, fid, reference)
        )

    def frame_velocity(self, name: str, frame: ReferenceFrame = "local_world_aligned") -> np.ndarray:
        """Spatial velocity [v; ω] of frame ``name`` [m/s, rad/s], shape (6,)."""
        return self.frame_jacobian(name, frame) @ self._v

    def frame_drift(self, name: str, frame: ReferenceFrame = "local_world_aligned") -> np.ndarray:
        """Classical acceleration of frame ``name`` at q̈ = 0: J̇ q̇, shape (6,).

        The frame acceleration is then ``J q̈ + J̇ q̇`` (linear part: the classical
        acceleration of the frame origin, not the spatial one).
        """
        reference = _REFERENCE_FRAMES[frame]
        fid = self.frame_id(name)
        return self._cached(
            ("dJv", fid, frame),
            lambda: pin.getFrameClassicalAcceleration(self.model, self.data, fid, reference).vector,
        )

    def frame_spatial_drift(self, name: str,
                            frame: ReferenceFrame = "local_world_aligned") -> np.ndarray:
        """Spatial acceleration of frame ``name`` at q̈ = 0 [m/s², rad/s²], shape (6,).

        Its linear part is the classical drift minus ω × v (Pinocchio's frame
        acceleration): the acceleration of the body's material point at the frame
        origin seen as a spatial vector, J̇ q̇ of the spatial Jacobian's time derivative.
        """
        reference = _REFERENCE_FRAMES[frame]
        fid = self.frame_id(name)
        return self._cached(
            ("dJv spatial", fid, frame),
            lambda: pin.getFrameAcceleration(self.model, self.data, fid, reference).vector,
        )

    # --- centre of mass ----------------------------------------------------------------

    def com(self) -> np.ndarray:
        """Centre of mass in the world [m], shape (3,)."""
        self._require_update()
        return self.data.com[0].copy()

    def com_velocity(self) -> np.ndarray:
        self._require_update()
        return self.data.vcom[0].copy()

    def com_jacobian(self) -> np.ndarray:
        """CoM Jacobian J_com, shape (3, nv)."""
        self._require_update()
        return self.data.Jcom

    def com_drift(self) -> np.ndarray:
        """CoM acceleration at q̈ = 0: J̇_com q̇ [m/s²], shape (3,)."""

        def compute() -> np.ndarray:
            scratch = self._com_drift_data
            pin.centerOfMass(self.model, scratch, self._q, self._v, self._zero_a, False)
            return scratch.acom[0].copy()

        return self._cached("com_drift", compute)

    # --- dynamics ----------------------------------------------------------------------

    @property
    def mass_matrix(self) -> np.ndarray:
        """Joint-space inertia M(q), symmetric, shape (nv, nv)."""

        def compute() -> np.ndarray:
            # computeAllTerms fills the upper triangle only: mirror it onto the lower one
            mass = self.data.M.copy()
            flat = mass.reshape(-1)
            flat[self._lower_entries] = flat[self._mirrored_entries]
            return mass

        return self._cached("M", compute)

    @property
    def nonlinear_effects(self) -> np.ndarray:
        """n = N q̇ − g (Coriolis, centrifugal and gravity; Pinocchio's ``nle``), shape (nv,)."""
        self._require_update()
        return self.data.nle

    @property
    def gravity_force(self) -> np.ndarray:
        """Generalized gravity force g(q) on the right-hand side of Eq. 1.39, shape (nv,)."""
        return self._cached("g", lambda: -self.data.g)

    @property
    def coriolis_matrix(self) -> np.ndarray:
        """Coriolis matrix N(q, q̇) (thesis Eq. 1.39, Pinocchio's C), shape (nv, nv)."""

        def compute() -> np.ndarray:
            scratch = self._coriolis_data
            return pin.computeCoriolisMatrix(self.model, scratch, self._q, self._v).copy()

        return self._cached("N", compute)

    @property
    def mass_matrix_inverse(self) -> np.ndarray:
        """M⁻¹, shape (nv, nv)."""

        def compute() -> np.ndarray:
            # Pinocchio's O(nv²) recursion (on scratch data), upper triangle mirrored
            scratch = self._inverse_data
            inverse = pin.computeMinverse(self.model, scratch, self._q).copy()
            flat = inverse.reshape(-1)
            flat[self._lower_entries] = flat[self._mirrored_entries]
            return inverse

        return self._cached("Minv", compute)

    def task_inertia(self, jacobian: np.ndarray) -> np.ndarray:
        """Task-space inertia Λ = (J M⁻¹ Jᵀ)⁻¹ for a task Jacobian J of shape (m, nv).

        A rank-deficient J gives the pseudo-inverse.
        """
        jacobian = np.asarray(jacobian, dtype=float)
        if jacobian.ndim != 2 or jacobian.shape[1] != self.nv:
            raise DimensionError(f"jacobian must have shape (m, {self.nv}), got {jacobian.shape}")
        mobility = jacobian @ self.mass_matrix_inverse @ jacobian.T
        return np.linalg.pinv(mobility, hermitian=True)

    @property
    def kinetic_energy(self) -> float:
        """½ q̇ᵀ M q̇ [J]."""
        self._require_update()
        return float(self.data.kinetic_energy)

    @property
    def potential_energy(self) -> float:
        """Gravitational potential energy [J] (zero at z = 0)."""
        self._require_update()
        return float(self.data.potential_energy)

    # --- report ------------------------------------------------------------------------

    def summary(self, frames: Iterable[str] = ()) -> str:
        """Human-readable description: DoF, mass, limits, and the positions of ``frames``."""
        lines = [
            f"model {self.model.name!r}: nq = {self.nq}, nv = {self.nv}, actuated = {self.na}",
            f"total mass {self.total_mass:.3f} kg",
            f"{'joint':<18} {'q_min':>8} {'q_max':>8} {'v_max':>8} {'tau_max':>8}",
        ]
        for row, name in enumerate(self.actuated_joint_names):
            iq = self._q_range(name)[0]
            lines.append(
                f"{name:<18} {self.q_min[iq]:8.3f} {self.q_max[iq]:8.3f} "
                f"{self.v_max[self.actuated_dofs[row]]:8.2f} {self.tau_max[row]:8.2f}"
            )
        frames = list(frames)
        if frames:
            lines.append(f"{'frame':<18} {'x':>8} {'y':>8} {'z':>8}   (world, at the last update)")
            for name in frames:
                x, y, z = self.frame_position(name)
                lines.append(f"{name:<18} {x:8.4f} {y:8.4f} {z:8.4f}")
        return "\n".join(lines)
