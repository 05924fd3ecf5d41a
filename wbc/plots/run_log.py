"""Read-only access to a run log (HDF5): datasets as numpy arrays, attributes, names.

The layout is the simulator's (:mod:`wbc.sim.hdf5_logger`, format ``wbc.sim/1``) plus the
experiment runner's groups (``/control``, ``/com``, ``/zmp``, ``/support_polygon``,
``/walking``, ``/events``, ``/scene``). Row i of every series is time ``/timeline[i]``; a
quantity of a step (a torque, a contact force, a task weight) in row i is the one of the
step that ended at ``/timeline[i]``, and row 0 holds zeros, NaN or False.

Any group may be missing from a log of an older version: :meth:`RunLog.series` raises
:class:`~wbc.exceptions.MissingDataError` naming the dataset, and :meth:`RunLog.has`
lets a reader draw what there is and say what is missing.
"""

from __future__ import annotations

import json
from pathlib import Path
from types import TracebackType

import h5py
import numpy as np

from wbc.exceptions import ConfigError, MissingDataError


def _absolute(dataset: str) -> str:
    return dataset if dataset.startswith("/") else f"/{dataset}"


class RunLog:
    """An HDF5 run log opened read-only; use as a context manager or call :meth:`close`.

    Args:
        path: the ``log.h5`` file.

    Raises:
        ConfigError: the file does not exist or is not an HDF5 file.
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        if not self.path.is_file():
            raise ConfigError(f"run log {str(self.path)!r} does not exist")
        try:
            self._file = h5py.File(self.path, "r")
        except OSError as exc:
            raise ConfigError(f"run log {str(self.path)!r} is not an HDF5 file: {exc}") from exc

    def close(self) -> None:
        self._file.close()

    def __enter__(self) -> RunLog:
        return self

    def __exit__(self, kind: type[BaseException] | None, error: BaseException | None,
                 traceback: TracebackType | None) -> None:
        self.close()

    # --- datasets and groups --------------------------------------------------------------

    def has(self, dataset: str) -> bool:
        """Whether ``dataset`` (e.g. ``"/control/tau"``) is a dataset of the log."""
        item = self._file.get(_absolute(dataset))
        return isinstance(item, h5py.Dataset)

    def has_group(self, group: str) -> bool:
        return isinstance(self._file.get(_absolute(group)), h5py.Group)

    def missing(self, dataset: str, needed_by: str = "") -> MissingDataError:
        """The error saying that ``dataset`` is absent (``needed_by``: what needs it)."""
        dataset = _absolute(dataset)
        who = f"{needed_by} needs" if needed_by else "needs"
        return MissingDataError(
            f"{who} dataset {dataset!r}, which run log {self.path.name!r} does not have "
            f"(its top-level groups: {', '.join(sorted(self._file.keys())) or 'none'})", dataset)

    def series(self, dataset: str) -> np.ndarray:
        """The array of ``dataset``; raises :class:`MissingDataError` if absent."""
        if not self.has(dataset):
            raise self.missing(dataset)
        return np.asarray(self._file[_absolute(dataset)][()])

    def children(self, group: str) -> list[str]:
        """Names of the members of ``group`` (sorted), empty if the group is absent."""
        item = self._file.get(_absolute(group))
        return sorted(item.keys()) if isinstance(item, h5py.Group) else []

    def attrs(self, path: str = "/") -> dict[str, object]:
        """Attributes of a group or dataset ({} if absent); strings decoded."""
        item = self._file.get(_absolute(path))
        if item is None:
            return {}
        return {key: value.decode() if isinstance(value, bytes) else value
                for key, value in item.attrs.items()}

    # --- what every plot reads ------------------------------------------------------------

    @property
    def timeline(self) -> np.ndarray:
        """Times of the rows [s] (T,)."""
        return self.series("/timeline")

    @property
    def experiment(self) -> str:
        """The experiment's name (root attribute ``experiment``; else the file's folder name)."""
        name = self.attrs().get("experiment")
        return str(name) if name else (self.path.parent.name or self.path.stem)

    @property
    def actuated_joint_names(self) -> tuple[str, ...]:
        """Names of the actuated joints, the order of ``/control/tau``'s columns."""
        names = self.attrs().get("actuated_joint_names")
        if names is None:
            raise MissingDataError(
                f"run log {self.path.name!r} has no root attribute 'actuated_joint_names'",
                "attribute actuated_joint_names of /")
        return tuple(json.loads(names))

    @property
    def events(self) -> list[dict]:
        """Events fired during the run, [{"t": s, "event": name, "actions": [...]}] ([] if none)."""
        text = self.attrs("/events").get("log")
        return list(json.loads(text)) if text else []

    def __repr__(self) -> str:
        return f"RunLog({str(self.path)!r})"
