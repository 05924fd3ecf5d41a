"""Smooth changes of a task weight over time (Eq. 2.50).

Between two knots (t_e, ω_prev) and (t_s, ω_next) the weight follows the
logarithmic law

    ω(t) = exp((log ω_next − log ω_prev) (t − t_e) / (t_s − t_e) + log ω_prev),

constant ω_prev before t_e and ω_next after t_s: importances are a matter of
order, so the weight moves linearly on a logarithmic scale. A schedule with more
knots chains such transitions.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from wbc.exceptions import ConfigError


class WeightSchedule:
    """A weight ω(t) [-] through knots (time [s], weight), log-interpolated (Eq. 2.50).

    Args:
        knots: (time, weight) pairs with strictly increasing times and positive weights
            (the logarithmic law has no zero: use a tiny weight such as 1e-9 for "off").
    """

    def __init__(self, knots: Sequence[tuple[float, float]]) -> None:
        if len(knots) == 0:
            raise ConfigError("a weight schedule needs at least one (time, weight) knot")
        times = np.array([float(t) for t, _ in knots])
        weights = np.array([float(w) for _, w in knots])
        if not (np.all(np.isfinite(times)) and np.all(np.isfinite(weights))):
            raise ConfigError(f"weight schedule knots must be finite, got {list(knots)}")
        if np.any(np.diff(times) <= 0.0):
            raise ConfigError(f"weight schedule times must increase strictly, got {times.tolist()}")
        if np.any(weights <= 0.0):
            raise ConfigError(
                f"weight schedule weights must be positive for the logarithmic law (Eq. 2.50), "
                f"got {weights.tolist()}; use a tiny weight such as 1e-9 instead of 0"
            )
        self.times = times
        self.weights = weights
        self._log_weights = np.log(weights)

    @classmethod
    def transition(
        cls, weight_from: float, weight_to: float, start: float, duration: float
    ) -> WeightSchedule:
        """From ``weight_from`` to ``weight_to`` between ``start`` and ``start + duration`` [s]."""
        if not duration > 0.0:
            raise ConfigError(f"weight transition duration must be positive, got {duration} s")
        return cls([(start, weight_from), (start + duration, weight_to)])

    def __call__(self, t: float) -> float:
        """The weight at time ``t`` [s]."""
        return float(np.exp(np.interp(t, self.times, self._log_weights)))

    @property
    def end(self) -> float:
        """Time of the last knot [s]: the weight is constant afterwards."""
        return float(self.times[-1])

    def __repr__(self) -> str:
        knots = ", ".join(f"({t:g}, {w:g})" for t, w in zip(self.times, self.weights))
        return f"WeightSchedule([{knots}])"
