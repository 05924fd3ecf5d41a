"""3D web view (viser) of a run: replay of a finished log, or live during a simulation.

The names are imported on first use: viser and the meshes' libraries take ≈ 0.9 s to
import, which the ``wbc`` command pays only when it shows something.
"""

from __future__ import annotations

import importlib
from typing import Any

_MODULES = {
    "RUNNER_GROUPS": "wbc.viz.log_source",
    "Hdf5LogSource": "wbc.viz.hdf5_source",
    "LiveLogSource": "wbc.viz.live_source",
    "LiveViewer": "wbc.viz.live_viewer",
    "LogSource": "wbc.viz.log_source",
    "ReplayClock": "wbc.viz.replay_clock",
    "Viewer": "wbc.viz.viewer",
    "add_command": "wbc.viz.command",
}

__all__ = [
    "RUNNER_GROUPS",
    "Hdf5LogSource",
    "LiveLogSource",
    "LiveViewer",
    "LogSource",
    "ReplayClock",
    "Viewer",
    "add_command",
]


def __getattr__(name: str) -> Any:
    if name not in _MODULES:
        raise AttributeError(f"module 'wbc.viz' has no attribute {name!r}")
    value = getattr(importlib.import_module(_MODULES[name]), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)
