"""The figures an experiment reports in ``metrics.json``, by metric set.

Every run measures the ``base`` set (QP failures, control-step times, the largest
per-step torque jump and when it occurs, torque ratio, root drop, ZMP margin); a config
adds sets by name in ``outputs.metrics`` (``standing``, ``swinging``, ``walking``, …).
A set is a class decorated with :func:`register`, built with the experiment before the
first step, updated after every step and summarised at the end; each module of this
package holds the sets of one family of experiments and is found on import. Lengths
[m], angles [rad], forces [N], torques [N·m], times [s].
"""

from __future__ import annotations

import importlib
import math
import pkgutil
from typing import TYPE_CHECKING, Protocol

if TYPE_CHECKING:
    from wbc.scenarios.experiment import Experiment


class MetricSet(Protocol):
    """``name``: the set's name in configs; ``names``: the keys :meth:`result` gives."""

    name: str
    names: tuple[str, ...]

    def __init__(self, run: Experiment) -> None: ...

    def update(self, run: Experiment) -> None: ...

    def result(self, run: Experiment) -> dict: ...


#: {set name: class}
REGISTRY: dict[str, type] = {}


def register(cls: type) -> type:
    """Class decorator: make a metric set available to configs under ``cls.name``."""
    if cls.name in REGISTRY and REGISTRY[cls.name] is not cls:
        raise ValueError(f"two metric sets are named {cls.name!r}")
    REGISTRY[cls.name] = cls
    return cls


def metric_names() -> dict[str, tuple[str, ...]]:
    """{set name: metric keys} of every registered set."""
    return {name: cls.names for name, cls in REGISTRY.items()}


def check_expectations(metrics: dict, expect: dict) -> dict[str, dict]:
    """{metric: {value, min, max, passed}} of the config's ``expect`` bounds."""
    verdict = {}
    for name, bound in expect.items():
        value = metrics.get(name)
        numeric = isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)
        passed = numeric and (bound.min is None or value >= bound.min) and (
            bound.max is None or value <= bound.max)
        verdict[name] = {"value": value, "min": bound.min, "max": bound.max, "passed": bool(passed)}
    return verdict


for _module in pkgutil.iter_modules(__path__):
    importlib.import_module(f"{__name__}.{_module.name}")
