"""Optimality residuals of a QP point: primal, dual, complementarity (KKT, §2.2.2-2.2.3).

For min ½ xᵀPx + qᵀx s.t. A x = b, G x ≤ h, lb ≤ x ≤ ub with multipliers y (free),
z ≥ 0 and z_box (negative on an active lower bound, positive on an active upper one):

    primal  r_p = max(‖A x − b‖∞, [G x − h]⁺, [lb − x]⁺, [x − ub]⁺)
    dual    r_d = max(‖P x + q + Aᵀy + Gᵀz + z_box‖∞, [−z]⁺)
    gap     r_g = |xᵀPx + qᵀx + bᵀy + hᵀz + lbᵀ z_box⁻ + ubᵀ z_box⁺|

(the gap is the duality gap of the QP; it vanishes with complementary slackness).
Each residual comes with the magnitude of the terms it is made of, so that a
tolerance ε reads as the usual absolute + relative criterion r ≤ ε · max(1, scale).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import qpsolvers


@dataclass(frozen=True)
class KKTResiduals:
    """Residuals and the magnitudes they compare to (see module docstring)."""

    primal: float
    dual: float
    gap: float
    primal_scale: float
    dual_scale: float
    gap_scale: float

    def within(self, tolerance: float, margin: float) -> bool:
        """True when each residual ≤ margin · tolerance · max(1, its scale)."""
        return (self.primal <= margin * tolerance * max(1.0, self.primal_scale)
                and self.dual <= margin * tolerance * max(1.0, self.dual_scale)
                and self.gap <= margin * tolerance * max(1.0, self.gap_scale))


def _norm(vector: np.ndarray) -> float:
    return float(np.abs(vector).max()) if vector.size else 0.0


def _positive_part_max(vector: np.ndarray) -> float:
    return max(float(vector.max()), 0.0) if vector.size else 0.0


def primal_residual(problem: qpsolvers.Problem, x: np.ndarray) -> tuple[float, float]:
    """(r_p at x, magnitude max(‖x‖∞, ‖b‖∞, ‖A x‖∞, ‖h‖∞, ‖G x‖∞))."""
    residual, scale = 0.0, _norm(x)
    if problem.A is not None:
        Ax = problem.A @ x
        residual = max(residual, _norm(Ax - problem.b))
        scale = max(scale, _norm(Ax), _norm(problem.b))
    if problem.G is not None:
        Gx = problem.G @ x
        residual = max(residual, _positive_part_max(Gx - problem.h))
        scale = max(scale, _norm(Gx), _norm(problem.h))
    if problem.lb is not None:
        residual = max(residual, _positive_part_max(problem.lb - x))
    if problem.ub is not None:
        residual = max(residual, _positive_part_max(x - problem.ub))
    return residual, scale


def _bound_terms(bound: np.ndarray, multiplier: np.ndarray) -> tuple[float, float]:
    """(Σ bound_i · multiplier_i over finite bounds, largest multiplier on an infinite one)."""
    finite = np.isfinite(bound)
    if finite.all():
        return float(bound @ multiplier), 0.0
    return float(bound[finite] @ multiplier[finite]), _norm(multiplier[~finite])


def kkt_residuals(problem: qpsolvers.Problem, x: np.ndarray, y: np.ndarray | None,
                  z: np.ndarray | None, z_box: np.ndarray | None) -> KKTResiduals | None:
    """Residuals of (x, y, z, z_box), or None when a needed multiplier is missing."""
    n = x.size
    if problem.A is not None and (y is None or y.shape != (problem.A.shape[0],)):
        return None
    if problem.G is not None and (z is None or z.shape != (problem.G.shape[0],)):
        return None
    has_box = problem.lb is not None or problem.ub is not None
    if has_box and (z_box is None or z_box.shape != (n,)):
        return None
    primal, primal_scale = primal_residual(problem, x)
    Px = problem.P @ x
    stationarity = Px + problem.q
    dual_scale = max(_norm(Px), _norm(problem.q))
    gap_terms = [float(x @ Px), float(problem.q @ x)]
    sign_violation = 0.0
    if problem.A is not None:
        ATy = y @ problem.A
        stationarity += ATy
        dual_scale = max(dual_scale, _norm(ATy))
        gap_terms.append(float(problem.b @ y))
    if problem.G is not None:
        GTz = z @ problem.G
        stationarity += GTz
        dual_scale = max(dual_scale, _norm(GTz))
        gap_terms.append(float(problem.h @ z))
        sign_violation = max(sign_violation, _positive_part_max(-z))
    if has_box:
        stationarity += z_box
        dual_scale = max(dual_scale, _norm(z_box))
        # a multiplier on an absent (infinite) bound violates dual feasibility
        if problem.lb is not None:
            term, stray = _bound_terms(problem.lb, np.minimum(z_box, 0.0))
            gap_terms.append(term)
            sign_violation = max(sign_violation, stray)
        else:
            sign_violation = max(sign_violation, _positive_part_max(-z_box))
        if problem.ub is not None:
            term, stray = _bound_terms(problem.ub, np.maximum(z_box, 0.0))
            gap_terms.append(term)
            sign_violation = max(sign_violation, stray)
        else:
            sign_violation = max(sign_violation, _positive_part_max(z_box))
    dual = max(_norm(stationarity), sign_violation)
    gap = abs(sum(gap_terms))
    return KKTResiduals(primal=primal, dual=dual, gap=gap, primal_scale=primal_scale,
                        dual_scale=dual_scale, gap_scale=max(abs(t) for t in gap_terms))
