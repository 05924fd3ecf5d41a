"""The series of a running simulation, read from its :class:`wbc.sim.Hdf5Logger`.

The logger preallocates one array per series at ``init`` and fills row after row; this
source shows those arrays without copying (``logger.series``), and ``rows`` follows the
rows recorded so far (``logger.rows``). A viewer reads row ``rows - 1``, which the logger
has finished writing. The root attributes are those the logger will write: the layout's
own (from the simulated model, known once :meth:`LiveLogSource.attach` has seen the
world) and the ones other packages gave it (``logger.attrs``). Static datasets a runner
adds at the end of the run (footsteps, events) are not there during the run.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from wbc.sim.hdf5_logger import FORMAT
from wbc.viz.log_source import LogSource

if TYPE_CHECKING:
    from wbc.model import RobotModel
    from wbc.sim import Hdf5Logger
    from wbc.sim.world import World


def layout_attrs(model: RobotModel) -> dict[str, Any]:
    """Root attributes the logger writes for ``model`` (module :mod:`wbc.sim.hdf5_logger`)."""
    return {
        "format": FORMAT,
        "nq": model.nq,
        "nv": model.nv,
        "na": model.na,
        "joint_names": json.dumps(list(model.joint_names)),
        "actuated_joint_names": json.dumps(list(model.actuated_joint_names)),
        "urdf_path": str(model.urdf_path or ""),
        "gravity": np.asarray(model.model.gravity.linear),
    }


class LiveLogSource(LogSource):
    """The rows recorded so far by ``logger`` (none until its ``init``).

    Args:
        logger: the run's logger.
        world: the simulated world (or call :meth:`attach` when it is known).
    """

    def __init__(self, logger: Hdf5Logger, world: World | None = None) -> None:
        self.logger = logger
        self._layout_attrs: dict[str, Any] = {}
        if world is not None:
            self.attach(world)

    def attach(self, world: World) -> None:
        """Take the layout's root attributes from the simulated ``world``'s model."""
        self._layout_attrs = layout_attrs(world.model)

    @property
    def ready(self) -> bool:
        """Whether the logger has allocated its series (its ``init`` ran)."""
        return "timeline" in self.logger.series

    @property
    def series(self) -> Mapping[str, np.ndarray]:
        return self.logger.series

    @property
    def rows(self) -> int:
        return self.logger.rows if self.ready else 0

    @property
    def attrs(self) -> Mapping[str, Any]:
        return {**self._layout_attrs, **self.logger.attrs}

    @property
    def group_attrs(self) -> Mapping[str, Mapping[str, Any]]:
        return self.logger.group_attrs
