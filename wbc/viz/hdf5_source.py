"""A finished run log read once from its HDF5 file."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from wbc.exceptions import ConfigError
from wbc.viz.log_source import LogSource


def _python_attrs(attrs: h5py.AttributeManager) -> dict[str, Any]:
    """HDF5 attributes as Python values (str for strings, numpy arrays for vectors)."""
    values = {}
    for key, value in attrs.items():
        if isinstance(value, bytes):
            value = value.decode()
        elif isinstance(value, np.generic):
            value = value.item()
        values[key] = value
    return values


class Hdf5LogSource(LogSource):
    """Every dataset and attribute of ``path``, loaded into memory; the file is then closed.

    Args:
        path: a ``log.h5`` written by :class:`wbc.sim.Hdf5Logger` (and the runner).

    Raises:
        ConfigError: the file is missing, not HDF5, or has no ``/timeline`` or ``/q``.
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        if not self.path.is_file():
            raise ConfigError(f"run log {str(self.path)!r} does not exist")
        series: dict[str, np.ndarray] = {}
        group_attrs: dict[str, dict[str, Any]] = {}

        def load(name: str, item: h5py.Group | h5py.Dataset) -> None:
            if isinstance(item, h5py.Dataset):
                series[name] = item[()]
            if len(item.attrs):
                group_attrs[name] = _python_attrs(item.attrs)

        try:
            with h5py.File(self.path, "r") as file:
                file.visititems(load)
                attrs = _python_attrs(file.attrs)
        except OSError as exc:
            raise ConfigError(f"run log {str(self.path)!r} is not an HDF5 file: {exc}") from exc
        self._series, self._group_attrs, self._attrs = series, group_attrs, attrs
        self.check(f"run log {str(self.path)!r}")
        self._rows = int(len(series["timeline"]))

    @property
    def series(self) -> Mapping[str, np.ndarray]:
        return self._series

    @property
    def rows(self) -> int:
        return self._rows

    @property
    def attrs(self) -> Mapping[str, Any]:
        return self._attrs

    @property
    def group_attrs(self) -> Mapping[str, Mapping[str, Any]]:
        return self._group_attrs
