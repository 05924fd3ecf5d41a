"""What the viewer reads: the series of a run log as numpy arrays, and their attributes.

A log source holds the layout of :mod:`wbc.sim.hdf5_logger` (format ``wbc.sim/1``) plus
the experiment runner's groups: ``series`` maps a dataset path without the leading slash
(``"q"``, ``"frames/l_sole"``, ``"control/tasks/posture/weight"``) to its array, whose
first axis is time for a time series (row i at ``timeline[i]``); ``rows`` says how many
rows are filled (all of them for a finished log, those simulated so far for a live run);
``attrs`` holds the root attributes and ``group_attrs`` the attributes of every group and
dataset that has some, by path (``"scene/objects/box"``, ``"walking/footsteps"``).

Any runner group may be missing from an older log: :meth:`LogSource.missing_groups` says
which, and a viewer shows the rest.
"""

from __future__ import annotations

import json
from abc import ABC, abstractmethod
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from wbc.exceptions import ConfigError

#: Groups and datasets the experiment runner adds to the simulator's log, and what each gives.
RUNNER_GROUPS: dict[str, str] = {
    "control/tasks": "task weights, errors and goals",
    "control/contacts": "controller contact states and forces",
    "com": "centre of mass",
    "zmp": "zero moment point",
    "support_polygon": "support polygon",
    "walking/footsteps": "planned footsteps (walking only)",
    "events": "events fired during the run",
    "scene/objects": "environment objects",
    "scene/floor": "floor height and colour",
}

#: Series every log must have for a viewer to show anything.
REQUIRED_SERIES = ("timeline", "q")


class LogSource(ABC):
    """Series, filled row count and attributes of a run log (module docstring)."""

    @property
    @abstractmethod
    def series(self) -> Mapping[str, np.ndarray]:
        """Dataset path (no leading slash) → array; time series have T rows."""

    @property
    @abstractmethod
    def rows(self) -> int:
        """Number of time rows filled so far."""

    @property
    @abstractmethod
    def attrs(self) -> Mapping[str, Any]:
        """Root attributes (``urdf_path``, ``joint_names`` as a JSON list, ``nq``, ...)."""

    @property
    @abstractmethod
    def group_attrs(self) -> Mapping[str, Mapping[str, Any]]:
        """Attributes of groups and datasets, by path without the leading slash."""

    # --- derived queries ------------------------------------------------------------------

    def check(self, origin: str) -> None:
        """Raise :class:`ConfigError` naming ``origin`` if a required series is absent."""
        absent = [key for key in REQUIRED_SERIES if key not in self.series]
        if absent:
            raise ConfigError(
                f"{origin}: not a wbc run log, it has no {', '.join('/' + a for a in absent)} "
                f"(found: {', '.join(sorted(self.series)[:20]) or 'nothing'})"
            )

    def has(self, path: str) -> bool:
        """Whether ``path`` is a dataset, or a group holding datasets or attributes."""
        prefix = path.rstrip("/") + "/"
        return (
            path in self.series
            or path in self.group_attrs
            or any(key.startswith(prefix) for key in self.series)
            or any(key.startswith(prefix) for key in self.group_attrs)
        )

    def children(self, path: str) -> tuple[str, ...]:
        """Names directly under group ``path``, sorted (``"control/tasks"`` → task names)."""
        prefix = path.rstrip("/") + "/"
        names = {
            key[len(prefix):].split("/", 1)[0]
            for key in (*self.series, *self.group_attrs)
            if key.startswith(prefix)
        }
        return tuple(sorted(names))

    def missing_groups(self) -> tuple[str, ...]:
        """Runner groups (:data:`RUNNER_GROUPS`) this log does not have."""
        return tuple(group for group in RUNNER_GROUPS if not self.has(group))

    @property
    def timeline(self) -> np.ndarray:
        """Times of the filled rows [s], shape (rows,)."""
        return self.series["timeline"][: self.rows]

    def row_at(self, t: float) -> int:
        """Last filled row whose time is at most ``t`` [s] (0 before the start)."""
        index = int(np.searchsorted(self.timeline, t, side="right")) - 1
        return min(max(index, 0), max(self.rows - 1, 0))

    @property
    def floor_height(self) -> float:
        """z of the floor plane [m] (attr ``height`` of ``/scene/floor``, else 0)."""
        return float(self.group_attrs.get("scene/floor", {}).get("height", 0.0))

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Joints of the logged model in configuration order (root attr ``joint_names``)."""
        return tuple(decode_json_attr(self.attrs, "joint_names", []))

    @property
    def urdf_path(self) -> Path | None:
        """Robot description the log was recorded with, if any."""
        value = str(self.attrs.get("urdf_path", "") or "")
        return Path(value) if value else None


def decode_json_attr(attrs: Mapping[str, Any], key: str, default: Any) -> Any:
    """The JSON attribute ``key`` of ``attrs`` decoded, ``default`` if absent."""
    value = attrs.get(key)
    if value is None:
        return default
    if isinstance(value, bytes):
        value = value.decode()
    if isinstance(value, str):
        try:
            return json.loads(value)
        except json.JSONDecodeError as exc:
            raise ConfigError(f"log attribute {key!r} is not valid JSON: {value[:80]!r}") from exc
    return value
