"""Unilateral frictional point contact between two shapes, with torsional friction.

Contact frame: origin at the closest point of shape a, z axis the unit normal n
pointing from shape b to shape a (the direction of the normal force on a), x and y
tangent. The constrained velocity of a relative to b, in that frame, is

    t_k = [v_t1, v_t2, v_n, ω_n] = J_k q̇,
    J_k = [Rᵀ (J_a(p_a) − J_b(p_b)) ; nᵀ (J_ω,a − J_ω,b)]

with J(p) the Jacobian of a material point (:func:`wbc.model.shapes.point_jacobian`),
and the multiplier w_k = [f_t1, f_t2, f_n, m_n] is the force [N] and moment about n
[N·m] that b exerts on a (a receives +w_k, b receives −w_k). The torsional row is
present when ``torsion_radius`` r > 0.

Law (zero restitution, Coulomb friction, soft finger):

* unilateral: f_n ≥ 0, and the gap d (signed distance at t) is closed at t + dt at
  the latest: v_n(t + dt) ≥ −d/dt, with f_n (v_n + d/dt) = 0;
* friction: ‖f_t‖ ≤ μ f_n and |m_n| ≤ μ r f_n; inside these bounds the contact
  sticks (v_t = 0, ω_n = 0); on a bound it slides, the friction force opposing the
  slip (and the moment the spin).

Local solve (Algorithm 1, one call per Gauss-Seidel sweep), from the velocity t⁰
without this contact's force: no force if t⁰_n ≥ −d/dt; otherwise the sticking
force w = Ȳ[k, k]⁻¹ (t* − t⁰) with t* = (0, 0, −d/dt, 0); if it leaves the friction
bounds, the sliding force: the saturated components are μ f_n ê (ê opposite to the
resulting slip: maximal dissipation, :func:`tangential_friction`) and ±μ r f_n
(opposite to the spin), the unsaturated ones stick, and f_n gives v_n = −d/dt
exactly (:meth:`SoftFingerContact._sliding_force`). The contact is active when d < ``proximity``.
"""

from __future__ import annotations

import math

import numpy as np

from wbc.exceptions import ConfigError
from wbc.model.shapes import (
    WORLD_FRAME,
    Shape,
    check_pair,
    model_shape_distance,
    normal_basis,
    point_jacobian,
)
from wbc.sim.constraint import Constraint, inverse_or_pseudo_inverse

#: Approach speed [m/s] above which a contact farther than ``proximity`` may be missed.
MAX_APPROACH_SPEED = 20.0
#: Cap on the inner iterations (tangential, torsional, normal) of one sliding solve.
SLIDING_INNER_ITERATIONS = 8


def tangential_friction(admittance: np.ndarray, velocity: np.ndarray, bound: float) -> tuple[float, float]:
    """Friction force f_t (2,) of magnitude ≤ ``bound`` that opposes the resulting slip.

    The slip is v_t = c + A f_t (A = ``admittance`` 2×2, c = ``velocity``). If the
    sticking force −A⁻¹c is within the bound, it is returned; otherwise the force of
    maximal dissipation f_t = −bound · v_t/‖v_t‖, i.e. (A + λI) f_t = −c with λ > 0
    such that ‖f_t‖ = bound. 1/‖f_t(λ)‖ is nearly affine in λ (exactly for isotropic
    A), so regula falsi (Illinois) on it converges in a few steps.
    """
    a, b, c, d = float(admittance[0, 0]), float(admittance[0, 1]), float(admittance[1, 0]), float(admittance[1, 1])
    cx, cy = float(velocity[0]), float(velocity[1])
    regularisation = 1e-12 * (abs(a) + abs(d)) + 1e-300  # an immobile direction gets no force
    a, d = a + regularisation, d + regularisation

    def force(lam: float) -> tuple[float, float]:
        det = (a + lam) * (d + lam) - b * c
        return -((d + lam) * cx - b * cy) / det, -(-c * cx + (a + lam) * cy) / det

    if bound <= 0.0:
        return 0.0, 0.0
    fx, fy = force(0.0)
    if math.hypot(fx, fy) <= bound:
        return fx, fy

    def gap(lam: float) -> float:  # 1/‖f_t(λ)‖ − 1/bound, increasing in λ
        return 1.0 / math.hypot(*force(lam)) - 1.0 / bound

    low, high = 0.0, math.hypot(cx, cy) / bound + abs(a) + abs(d)
    gap_low, gap_high = gap(low), gap(high)
    while gap_high < 0.0:
        high *= 2.0
        gap_high = gap(high)
    side = 0
    for _ in range(60):
        lam = (low * gap_high - high * gap_low) / (gap_high - gap_low)
        value = gap(lam)
        if abs(value) * bound < 1e-10 or high - low < 1e-15 * high:
            break
        if value < 0.0:
            low, gap_low = lam, value
            if side == -1:
                gap_high *= 0.5
            side = -1
        else:
            high, gap_high = lam, value
            if side == 1:
                gap_low *= 0.5
            side = 1
    fx, fy = force(lam)
    norm = math.hypot(fx, fy)
    return fx * bound / norm, fy * bound / norm

INACTIVE, SEPARATING, STICKING, SLIDING = "inactive", "separating", "sticking", "sliding"


class SoftFingerContact(Constraint):
    """Frictional contact between ``shape_a`` and ``shape_b`` (a supported pair).

    Args:
        shape_a, shape_b: the two shapes; an unsupported pair raises
            :class:`~wbc.exceptions.UnsupportedPairError` here.
        mu: Coulomb friction coefficient μ (≥ 0).
        torsion_radius: r [m] of the torsional friction |m_n| ≤ μ r f_n; 0 removes the
            torsional row (a plain point contact).
        proximity: the contact is active when the signed distance is below it [m].
        name: constraint name (default ``"<shape_a>-<shape_b>"``).
    """

    def __init__(
        self,
        shape_a: Shape,
        shape_b: Shape,
        mu: float,
        *,
        torsion_radius: float = 0.01,
        proximity: float = 0.02,
        name: str | None = None,
    ) -> None:
        super().__init__(name or f"{shape_a.name}-{shape_b.name}")
        check_pair(shape_a, shape_b)
        for label, value in (("mu", mu), ("torsion_radius", torsion_radius), ("proximity", proximity)):
            if not (math.isfinite(value) and value >= 0.0):
                raise ConfigError(f"contact {self.name!r}: {label} must be finite and >= 0, got {value}")
        self.shapes = (shape_a, shape_b)
        self.mu = float(mu)
        self.torsion_radius = float(torsion_radius)
        self.proximity = float(proximity)
        self.rows = 4 if self.torsion_radius > 0.0 else 3
        self.distance = math.inf
        self.status = INACTIVE
        self._rotation = np.eye(3)
        self._basis_normal: np.ndarray | None = None  # normal_basis(normal), kept for reuse
        self._basis = np.eye(3)
        self._point = np.full(3, np.nan)
        self._force_world = np.zeros(3)
        self._moment = 0.0

    def init(self, world) -> None:
        super().init(world)
        for shape in self.shapes:
            if shape.frame != WORLD_FRAME:
                world.model.frame_id(shape.frame)

    # --- geometry ---------------------------------------------------------------------

    def _angular_jacobian(self, frame: str) -> np.ndarray:
        if frame == WORLD_FRAME:
            return np.zeros((3, self.world.model.nv))
        return self.world.model.frame_jacobian(frame, "local_world_aligned")[3:]

    def update(self, dt: float) -> None:
        shape_a, shape_b = self.shapes
        proximity = model_shape_distance(self.world.model, shape_a, shape_b)
        self.distance = proximity.distance
        model = self.world.model
        if proximity.distance >= self.proximity + MAX_APPROACH_SPEED * 2.0 * dt:
            self._active = False
            self._clear_force()
            return
        normal = -proximity.normal  # from b to a
        relative = point_jacobian(model, shape_a.frame, proximity.point_a) - point_jacobian(
            model, shape_b.frame, proximity.point_b
        )
        separation_rate = float(normal @ (relative @ self.world.model.v))
        # active if near, or if at the current speed the gap would fall below the threshold
        self._active = proximity.distance + 2.0 * dt * min(separation_rate, 0.0) < self.proximity
        if not self._active:
            self._clear_force()
            return
        if self._basis_normal is None or not (normal == self._basis_normal).all():
            self._basis_normal, self._basis = normal, normal_basis(normal)
        rotation = self._basis  # the same normal (a floor) gives the same basis
        jacobian = np.empty((self.rows, model.nv))
        jacobian[:3] = rotation.T @ relative
        if self.rows == 4:
            jacobian[3] = normal @ (self._angular_jacobian(shape_a.frame) - self._angular_jacobian(shape_b.frame))
        self.jacobian = jacobian
        self._rotation = rotation
        self._point = proximity.point_a

    # --- Gauss-Seidel -------------------------------------------------------------------

    def begin_solve(self, admittance: np.ndarray, dt: float, warm_start: bool = True) -> np.ndarray:
        self._inverse = inverse_or_pseudo_inverse(admittance)
        self._target = np.zeros(self.rows)
        self._target[2] = -self.distance / dt
        w = np.zeros(self.rows)
        if warm_start:
            w[:3] = self._rotation.T @ self._force_world
            if self.rows == 4:
                w[3] = self._moment
        self._w = w
        return w.copy()

    def solve(self, velocity: np.ndarray, admittance: np.ndarray, dt: float) -> np.ndarray:
        free = velocity - admittance @ self._w
        new = self._local_force(free, admittance)
        delta = new - self._w
        self._w = new
        return delta

    def _within_friction(self, w: np.ndarray, fn: float) -> tuple[bool, bool]:
        """Whether the tangential force and the moment are inside their bounds."""
        tangential_ok = math.hypot(w[0], w[1]) <= self.mu * fn * (1.0 + 1e-12)
        torsion_ok = self.rows == 3 or abs(w[3]) <= self.mu * self.torsion_radius * fn * (1.0 + 1e-12)
        return tangential_ok, torsion_ok

    def _local_force(self, free: np.ndarray, admittance: np.ndarray) -> np.ndarray:
        if free[2] >= self._target[2]:
            self.status = SEPARATING
            return np.zeros(self.rows)
        stick = self._inverse @ (self._target - free)
        if stick[2] > 0.0 and all(self._within_friction(stick, stick[2])):
            self.status = STICKING
            return stick
        self.status = SLIDING
        return self._sliding_force(free, admittance, stick)

    def _sliding_force(self, free: np.ndarray, admittance: np.ndarray, stick: np.ndarray) -> np.ndarray:
        """Force on the friction bounds, by block Gauss-Seidel inside the contact.

        With f_n (and m_n) fixed, the tangential force of maximal dissipation
        (:func:`tangential_friction`); then m_n, clipped to ±μ r f_n; then f_n from the
        normal row v_n = −d/dt; repeated until f_n settles.
        """
        y = admittance
        rhs = self._target - free  # velocity change each row must get
        if not y[2, 2] > 0.0:
            self.status = SEPARATING  # the normal row cannot move: nothing to push
            return np.zeros(self.rows)
        torsion = self.rows == 4 and y[3, 3] > 1e-12 * y[2, 2]  # no moment on an immobile spin
        fn = stick[2] if stick[2] > 0.0 else rhs[2] / y[2, 2]
        moment = 0.0
        ft1 = ft2 = 0.0
        for _ in range(SLIDING_INNER_ITERATIONS):
            if not fn > 0.0:
                self.status = SEPARATING
                return np.zeros(self.rows)
            coupling = y[:2, 2] * fn + (y[:2, 3] * moment if torsion else 0.0)
            ft1, ft2 = tangential_friction(y[:2, :2], free[:2] + coupling, self.mu * fn)
            if torsion:
                bound = self.mu * self.torsion_radius * fn
                moment = (rhs[3] - y[3, 0] * ft1 - y[3, 1] * ft2 - y[3, 2] * fn) / y[3, 3]
                moment = min(max(moment, -bound), bound)
            previous = fn
            fn = (rhs[2] - y[2, 0] * ft1 - y[2, 1] * ft2 - (y[2, 3] * moment if torsion else 0.0)) / y[2, 2]
            if abs(fn - previous) <= 1e-9 * abs(fn):
                break
        # the last pass, exactly: saturated components proportional to f_n, v_n = −d/dt
        tangent_bound, torsion_bound = self.mu * previous, self.mu * self.torsion_radius * previous
        tangent_saturated = math.hypot(ft1, ft2) >= tangent_bound * (1.0 - 1e-9) and tangent_bound > 0.0
        torsion_saturated = torsion and abs(moment) >= torsion_bound * (1.0 - 1e-9) and torsion_bound > 0.0
        fixed, per_fn = np.zeros(self.rows), np.zeros(self.rows)
        if tangent_saturated:
            per_fn[:2] = ft1 / previous, ft2 / previous
        else:
            fixed[:2] = ft1, ft2
        if torsion:
            if torsion_saturated:
                per_fn[3] = moment / previous
            else:
                fixed[3] = moment
        per_fn[2] = 1.0
        mobility = float(y[2] @ per_fn)
        fn = (rhs[2] - y[2] @ fixed) / mobility if mobility > 0.0 else 0.0
        if not fn > 0.0:
            self.status = SEPARATING
            return np.zeros(self.rows)
        return fixed + per_fn * fn

    def end_solve(self) -> None:
        self._force_world = self._rotation @ self._w[:3]
        self._moment = float(self._w[3]) if self.rows == 4 else 0.0

    def _clear_force(self) -> None:
        self._force_world = np.zeros(3)
        self._moment = 0.0
        self.status = INACTIVE

    # --- observables ------------------------------------------------------------------

    @property
    def force(self) -> np.ndarray:
        """Force that shape b exerts on shape a at :attr:`point`, world axes [N], shape (3,)."""
        return self._force_world.copy()

    @property
    def torsional_moment(self) -> float:
        """Moment about :attr:`normal` that shape b exerts on shape a [N·m]."""
        return self._moment

    @property
    def normal(self) -> np.ndarray:
        """Unit contact normal from shape b to shape a, world axes, shape (3,)."""
        return self._rotation[:, 2].copy()

    @property
    def point(self) -> np.ndarray:
        """Contact point on shape a in the world [m] (NaN before the first active step)."""
        return self._point.copy()

    @property
    def normal_force(self) -> float:
        """f_n = forceᵀ normal [N]."""
        return float(self._force_world @ self._rotation[:, 2])

    @property
    def tangential_force(self) -> np.ndarray:
        """Friction part of :attr:`force` (world axes) [N], shape (3,)."""
        return self._force_world - self.normal_force * self._rotation[:, 2]

    def recorded(self) -> dict[str, np.ndarray | float]:
        return {
            "force": self.force,
            "torsional_moment": self._moment,
            "point": self.point,
            "distance": self.distance,
        }
