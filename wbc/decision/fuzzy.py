"""Fuzzy values in [0, 1] and their operators (thesis §4.1.4).

NOT v = 1 − v; AND and OR are the minimum and the maximum (Zadeh's operators: AND of
two certainties is certain, of a certainty and a doubt is the doubt); LIN(v0, x, v1)
is the linear membership of §4.1.4.3: 0 below v0, 1 above v1, linear between (v1 < v0
gives the decreasing ramp). A desire is adequacy · opportunity (§4.1.2).
"""

from __future__ import annotations

import math

from wbc.exceptions import ConfigError


def clamp(value: float) -> float:
    """``value`` limited to [0, 1] (NaN is an error: a fuzzy value must be known)."""
    value = float(value)
    if math.isnan(value):
        raise ConfigError("a fuzzy value is NaN")
    return min(max(value, 0.0), 1.0)


def fuzzy_not(value: float) -> float:
    return 1.0 - clamp(value)


def fuzzy_and(*values: float) -> float:
    return min(clamp(v) for v in values)


def fuzzy_or(*values: float) -> float:
    return max(clamp(v) for v in values)


def lin(v0: float, x: float, v1: float) -> float:
    """LIN(v0, x, v1) of §4.1.4.3: 0 for x ≤ v0, (x − v0)/(v1 − v0) between, 1 for x ≥ v1.

    With v1 < v0 the ramp decreases (1 below v1, 0 above v0), e.g. "near" from a distance.
    """
    if v0 == v1:
        raise ConfigError(f"LIN needs v0 ≠ v1, got {v0} twice")
    return clamp((float(x) - v0) / (v1 - v0))


def desire(adequacy: float, opportunity: float) -> float:
    """δ = α · θ (§4.1.2)."""
    return clamp(adequacy) * clamp(opportunity)
