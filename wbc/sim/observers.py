"""Observers of a simulation: timing of the step's parts and energies.

An observer follows :func:`wbc.sim.simulate`: ``init(world, timeline)`` before the
first step, ``update(dt)`` after each step (the world is then at t + dt), ``finish()``
at the end.
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np

from wbc.sim.world import STEP_PARTS

if TYPE_CHECKING:
    from wbc.sim.world import World


@runtime_checkable
class Observer(Protocol):
    """What :func:`wbc.sim.simulate` calls on an observer."""

    def init(self, world: World, timeline: np.ndarray) -> None:
        """Before the first step."""

    def update(self, dt: float) -> None:
        """After each step of length ``dt`` [s]."""

    def finish(self) -> None:
        """After the last step."""


class PerfMonitor:
    """Wall-clock time per step and per part of it [s].

    Parts: ``model_update``, ``controllers``, ``constraints`` (Gauss-Seidel with its
    set-up), ``integration``, their sum ``step``, and ``loop`` (the whole loop
    iteration, observers included). Also the Gauss-Seidel iterations per step.
    """

    def __init__(self, name: str = "perf") -> None:
        self.name = name
        self.samples: dict[str, list[float]] = {}
        self.iterations: list[int] = []

    def init(self, world: World, timeline: np.ndarray) -> None:
        self._world = world
        self.samples = {part: [] for part in (*STEP_PARTS, "step", "loop")}
        self.iterations = []
        self._last = time.perf_counter()

    def update(self, dt: float) -> None:
        now = time.perf_counter()
        timings = self._world.timings
        for part in STEP_PARTS:
            self.samples[part].append(timings[part])
        self.samples["step"].append(sum(timings[part] for part in STEP_PARTS))
        self.samples["loop"].append(now - self._last)
        self.iterations.append(self._world.gs_iterations)
        self._last = now

    def finish(self) -> None:
        """Nothing to close; :meth:`summary` reads the samples."""

    def statistics(self) -> dict[str, dict[str, float]]:
        """Per part: ``median``, ``mean``, ``max`` and ``total`` [s]."""
        stats = {}
        for part, values in self.samples.items():
            array = np.asarray(values) if values else np.zeros(1)
            stats[part] = {
                "median": float(np.median(array)),
                "mean": float(array.mean()),
                "max": float(array.max()),
                "total": float(array.sum()),
            }
        return stats

    def summary(self) -> str:
        """A table of the median and mean time per step of each part [µs]."""
        stats = self.statistics()
        lines = [f"{len(self.iterations)} steps; Gauss-Seidel iterations per step: "
                 f"median {np.median(self.iterations) if self.iterations else 0:.0f}, "
                 f"max {max(self.iterations, default=0)}",
                 f"{'part':<14}{'median [µs]':>12}{'mean [µs]':>12}"]
        for part, values in stats.items():
            lines.append(f"{part:<14}{values['median'] * 1e6:12.1f}{values['mean'] * 1e6:12.1f}")
        return "\n".join(lines)


class EnergyMonitor:
    """Kinetic ½ q̇ᵀ M q̇, gravitational potential and total mechanical energy [J] over time.

    Arrays ``time``, ``kinetic``, ``potential``, ``total`` hold one value per state,
    the initial one included. The potential energy is the model's (zero at z = 0 for
    the model's gravity); the model is updated at the new state, which the next step
    then reuses for free.
    """

    def __init__(self, name: str = "energy") -> None:
        self.name = name
        self._time: list[float] = []
        self._kinetic: list[float] = []
        self._potential: list[float] = []

    def init(self, world: World, timeline: np.ndarray) -> None:
        self._world = world
        self._time, self._kinetic, self._potential = [], [], []
        self._record()

    def _record(self) -> None:
        world = self._world
        world.model.update(world.q, world.v)
        self._time.append(world.t)
        self._kinetic.append(world.model.kinetic_energy)
        self._potential.append(world.model.potential_energy)

    def update(self, dt: float) -> None:
        self._record()

    def finish(self) -> None:
        """Nothing to close; the arrays are ready."""

    @property
    def time(self) -> np.ndarray:
        return np.asarray(self._time)

    @property
    def kinetic(self) -> np.ndarray:
        return np.asarray(self._kinetic)

    @property
    def potential(self) -> np.ndarray:
        return np.asarray(self._potential)

    @property
    def total(self) -> np.ndarray:
        return self.kinetic + self.potential
