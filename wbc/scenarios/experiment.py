"""An experiment built from its config, run step by step, with its outputs.

Each step: the events fire on the current state, the world steps (the LQP controller
computes the torques inside, as a torque controller of the simulator), the
measurements (CoM, ZMP, support polygon) are taken, the metric sets and the log
record. A run writes into its output folder ``log.h5`` (layout of
:mod:`wbc.scenarios.recording`), ``metrics.json`` and ``plots/*.png``.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from wbc.config import Event, ExperimentConfig, TimeTrigger, WalkAction, load_config
from wbc.exceptions import ConfigError, SimulationDiverged
from wbc.lqp import BehaviourController
from wbc.scenarios.control import build_controller, build_walking, initial_posture
from wbc.scenarios.events import EventEngine
from wbc.scenarios.measurements import Measurements
from wbc.scenarios.metric_sets import REGISTRY, check_expectations
from wbc.scenarios.names import check_names
from wbc.scenarios.recording import add_run_channels, add_run_summary
from wbc.scenarios.scene import FLOOR, build_model, build_world, initial_configuration
from wbc.sim import Hdf5Logger, TorqueController

Progress = Callable[[int, int], None]


@dataclass
class RunResult:
    """What a run produced: ``metrics`` (``metrics.json``), the ``expect`` verdicts, files."""

    metrics: dict[str, Any]
    checks: dict[str, dict] = field(default_factory=dict)
    out_dir: Path | None = None
    log_path: Path | None = None
    plots: list[Path] = field(default_factory=list)
    error: str | None = None

    @property
    def passed(self) -> bool:
        """No error, no failed QP, every ``expect`` bound met."""
        return (self.error is None and self.metrics.get("qp_failures", 1) == 0
                and all(c["passed"] for c in self.checks.values()))


def _json_ready(value):
    """NaN and infinities become null: ``metrics.json`` stays standard JSON."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _json_ready(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_json_ready(v) for v in value]
    if isinstance(value, np.generic):
        return _json_ready(value.item())
    return value


class Experiment:
    """The model, world, controller, events and measurements of ``config``.

    Args:
        config: a validated experiment.
        base_dir: folder that relative paths of the config (the URDF) start from.
        source: name of the config in error messages (its file).
    """

    def __init__(self, config: ExperimentConfig, base_dir: Path | None = None,
                 source: str = "<config>") -> None:
        self.config = config
        self.model = model = build_model(config, base_dir)
        check_names(config, model, source)
        self.q0 = initial_configuration(config, model)
        self.scene = build_world(config, model, self.q0)
        self.world = self.scene.world
        self.walking = build_walking(config, model)
        self.posture = initial_posture(model)  # model updated at q0 by the builders
        self.controller = build_controller(config, model, self.scene.shapes, self.walking,
                                           self.posture)
        top = (BehaviourController(self.controller, [self.walking]) if self.walking is not None
               else self.controller)
        self.world.add_controller(TorqueController(top, name="lqp"))
        self.floor_contacts = [
            contact for group in config.simulation.contacts if group.against == FLOOR
            for name, contact in self.scene.contacts.items() if name in group.contact_names()]
        floor = config.environment.floor
        self.measurements = Measurements(self.world, self.floor_contacts,
                                         floor.height if floor is not None else 0.0)
        events = list(config.events)
        if config.walking is not None and config.walking.goal is not None:
            events.insert(0, Event(name="walking_start", when=TimeTrigger(time=config.walking.start),
                                   do=[WalkAction(walk=config.walking.goal)]))
        self.events = EventEngine(events, model, self.scene, self.controller, self.walking,
                                  self.posture)
        self.decision = None
        if config.decision is not None:
            from wbc.decision.runner import DecisionRunner

            self.decision = DecisionRunner(self, config.decision, base_dir)
        self.wall_time = 0.0

    @classmethod
    def from_file(cls, path: str | Path, overrides: Mapping[str, Any] | None = None) -> Experiment:
        """Load, validate and build the experiment file ``path``."""
        path = Path(path)
        return cls(load_config(path, overrides), base_dir=path.parent, source=str(path))

    @property
    def walk_goal(self) -> tuple[np.ndarray, float] | None:
        """(mid-feet goal [m], final heading [rad]) of the last walk started, if any."""
        return self.events.walk_goals[-1] if self.events.walk_goals else None

    def step(self) -> None:
        """One step: events and decision at the current state, the world (with the
        controller inside), then the measurements at the new state."""
        t = self.world.t
        self.events.update(t)
        if self.decision is not None:
            self.decision.update(t)
        self.world.step(self.config.dt)
        self.measurements.update()

    def run(self, out_dir: str | Path | None = None, *, progress: Progress | None = None,
            observers: Sequence = (), viewers: Sequence[Callable] = (),
            plots: bool = True) -> RunResult:
        """Simulate ``config.duration`` and write the outputs into ``out_dir`` (if given).

        ``observers``: extra simulator observers (``init(world, timeline)``, ``update(dt)``,
        ``finish()``). ``viewers``: factories ``logger -> observer`` of observers that read
        the run's log as it fills (a live 3D view); they need ``out_dir``. A diverging
        simulation stops the run; what was recorded is written and :attr:`RunResult.error`
        says why.
        """
        config, world = self.config, self.world
        steps = int(round(config.duration / config.dt))
        timeline = np.arange(steps + 1) * config.dt
        out = Path(out_dir) if out_dir is not None else None
        logger = None
        if out is not None and config.outputs.log:
            logger = Hdf5Logger(out / "log.h5", frames=config.outputs.frames)
            add_run_channels(logger, self)
        if viewers and logger is None:
            raise ConfigError("a live view reads the run's log: give an output folder and "
                              "keep outputs.log on")
        observers = [*observers, *(make(logger) for make in viewers)]
        self.measurements.update()
        metric_sets = [REGISTRY[n](self) for n in ("base", *config.outputs.metrics)]
        if logger is not None:
            logger.init(world, timeline)
        for observer in observers:
            observer.init(world, timeline)
        error = None
        clock = time.perf_counter()
        try:
            for step in range(steps):
                self.step()
                for metric in metric_sets:
                    metric.update(self)
                if logger is not None:
                    logger.update(config.dt)
                for observer in observers:
                    observer.update(config.dt)
                if progress is not None:
                    progress(step + 1, steps)
        except SimulationDiverged as exc:
            error = f"the simulation diverged at t = {world.t:.4g} s: {exc}"
        self.wall_time = time.perf_counter() - clock
        metrics: dict[str, Any] = {"experiment": config.name}
        for metric in metric_sets:
            metrics.update(metric.result(self))
        metrics["error"] = error
        result = RunResult(_json_ready(metrics), check_expectations(metrics, config.expect),
                           out, error=error)
        metrics_checks = _json_ready(result.checks)
        if logger is not None:
            add_run_summary(logger, self)
            logger.finish()
            result.log_path = logger.path
        for observer in observers:
            observer.finish()
        if out is not None:
            out.mkdir(parents=True, exist_ok=True)
            document = {**result.metrics, "expect": metrics_checks, "passed": result.passed}
            (out / "metrics.json").write_text(json.dumps(document, indent=2) + "\n")
            if plots and result.log_path is not None:
                result.plots = self._plots(result.log_path, out / "plots")
        return result

    def _plots(self, log: Path, folder: Path) -> list[Path]:
        from wbc.plots import make_plots

        return make_plots(log, folder, self.config.outputs.plots)


def run_experiment(path: str | Path, out_dir: str | Path | None = None,
                   overrides: Mapping[str, Any] | None = None, **options) -> RunResult:
    """Build and run the experiment file ``path`` (see :meth:`Experiment.run`)."""
    return Experiment.from_file(path, overrides).run(out_dir, **options)
