"""Experiments from their configs: scene, controller, events, measurements, metrics, logs.

``Experiment.from_file("configs/walking.yaml").run("runs/walking")`` builds the model, the
simulated world and the LQP controller of an experiment file (:mod:`wbc.config`), runs
it with its events and writes the log, ``metrics.json`` and the plots.
"""

from wbc.scenarios.events import EventEngine, FiredEvent
from wbc.scenarios.experiment import Experiment, RunResult, run_experiment
from wbc.scenarios.measurements import Measurements
from wbc.scenarios.metric_sets import REGISTRY as METRIC_SETS
from wbc.scenarios.metric_sets import check_expectations, metric_names
from wbc.scenarios.names import check_names
from wbc.scenarios.scene import Scene, build_model, build_world, initial_configuration

__all__ = [
    "METRIC_SETS",
    "EventEngine",
    "Experiment",
    "FiredEvent",
    "Measurements",
    "RunResult",
    "Scene",
    "build_model",
    "build_world",
    "check_expectations",
    "check_names",
    "initial_configuration",
    "metric_names",
    "run_experiment",
]
