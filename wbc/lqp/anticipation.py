"""Acceleration bounds that keep a predicted position on the right side of a limit.

Under a constant acceleration a, a coordinate with gap g = limit − x ≥ 0 to its
limit and rate r = ẋ reaches x + s r + s² a / 2 after s seconds. Eqs. 2.5 and 2.7
require the limit to hold at the anticipation horizon s = h:

    a ≤ 2 (g − h r) / h²                                                   (Eq. 2.5)

On its own this bound lets the coordinate overshoot: held active it is the
spring-damper ẍ = −(2/h²) x − (2/h) ẋ, damping ratio 1/√2, which crosses the limit
before settling back (by 4 % of the approach amplitude in continuous time, more
in discrete time). Requiring the limit at *every* s in [s_min, h] instead adds the
uniform braking that stops the coordinate on the limit: the tightest of these
linear bounds is

    a ≤ min over s ∈ [s_min, h] of 2 (g − s r) / s²,

attained at s = s_min, s = h or s* = 2 g / r (where the bound is −r² / (2 g),
stopping exactly on the limit). With s_min the control period, the first step's
prediction is included.

Behind a limit (g < 0, after a model mismatch pushed the coordinate over it), the
horizon bound (Eq. 2.5) alone brings it back only with the time constant of h: an
acceleration error of a few rad/s² (the simulator integrates Coriolis forces
implicitly, the controller explicitly) then keeps it millimetres beyond. The bound
there is min(f(h), max(f(s_min), f(h) − a_r)): the one-step return f(s_min),
but never more than ``recovery`` a_r stronger than Eq. 2.5.
"""

from __future__ import annotations

import numpy as np

PREDICTIONS: tuple[str, ...] = ("horizon", "endpoint")


def _bound_at(gap: np.ndarray, rate: np.ndarray, s: np.ndarray | float) -> np.ndarray:
    return 2.0 * (gap - s * rate) / (s * s)


def upper_acceleration_bound(
    gap: np.ndarray,
    rate: np.ndarray,
    horizon: float,
    step: float,
    prediction: str = "horizon",
    recovery: float = np.inf,
) -> np.ndarray:
    """Largest acceleration keeping x + s ẋ + s² a / 2 below the limit (module docstring).

    Args:
        gap: limit − x [m or rad], any shape; +inf where there is no limit.
        rate: ẋ [m/s or rad/s], same shape.
        horizon: anticipation h [s].
        step: s_min [s], the control period (≤ h).
        prediction: ``"horizon"`` (every s in [step, h]) or ``"endpoint"`` (s = h only,
            exactly Eqs. 2.5 / 2.7).
        recovery: a_r, the largest extra deceleration behind the limit [m/s² or rad/s²].

    Returns:
        The bound on a [m/s² or rad/s²] (+inf where the gap is infinite).
    """
    gap = np.asarray(gap, dtype=float)
    rate = np.asarray(rate, dtype=float)
    unlimited = np.isinf(gap)
    with np.errstate(divide="ignore", invalid="ignore"):  # inf − inf where there is no limit
        at_horizon = _bound_at(gap, rate, horizon)
        if prediction == "endpoint":
            return np.where(unlimited, np.inf, at_horizon)
        step = min(step, horizon)
        approaching = rate > 0.0
        critical = np.where(approaching, 2.0 * gap / np.where(approaching, rate, 1.0), horizon)
        critical = np.minimum(np.maximum(critical, step), horizon)
        at_step = _bound_at(gap, rate, step)
        bound = np.minimum(np.minimum(at_horizon, at_step), _bound_at(gap, rate, critical))
        behind = np.minimum(at_horizon, np.maximum(at_step, at_horizon - recovery))
    bound = np.where(gap >= 0.0, bound, behind)
    return np.where(unlimited, np.inf, bound)
