"""Reading the bundled experiments' runs (once per session, through ``wbc run``)."""

from __future__ import annotations

import h5py
import numpy as np

from tests.scenarios.conftest import run_bundled


def passed_metrics(name: str, *options: str) -> dict:
    """metrics.json of bundled config ``name`` run with ``options``, which must pass its
    bounds without a failed QP."""
    code, metrics, _ = run_bundled(name, *options)
    assert code == 0, metrics["expect"]
    assert metrics["qp_failures"] == 0 and metrics["error"] is None
    return metrics


def log_file(name: str, *options: str) -> h5py.File:
    """The run's log.h5, open for reading (close it, or use it in a ``with``)."""
    return h5py.File(run_bundled(name, *options)[2] / "log.h5", "r")


def logged(name: str, *datasets: str) -> dict[str, np.ndarray]:
    """The timeline and ``datasets`` of the run's log.h5."""
    _, _, out = run_bundled(name)
    with h5py.File(out / "log.h5", "r") as file:
        return {key: file[key][()] for key in ("timeline", *datasets)}


def row_at(log: dict, t: float) -> int:
    """The log row closest to time ``t``."""
    return int(np.argmin(np.abs(log["timeline"] - t)))
