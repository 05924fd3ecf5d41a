"""Watch a simulation while it runs: a simulator observer drawing its logger's newest row.

``simulate(world, timeline, [logger, LiveViewer(logger)])``: after each step the viewer
draws the newest row if 1/30 s has passed since its last frame, in the simulation's
thread and between two steps (no lock on the logger's arrays, no frame queued: a slow
simulation shows fewer rows, a fast one skips rows). Drawing also waits until it has
taken at most ``max_share`` (10 %) of the wall time since the previous frame: a frame
of d seconds is followed by d (1 − s)/s seconds of simulation at least, so the viewer
slows the run by at most that share (plus a clock reading per step), whatever the
cost of drawing on the machine. The GUI's callbacks only record what the user asked;
the next frame applies it. When the run ends the viewer keeps serving and replays the
finished log until :meth:`LiveViewer.close`.
"""

from __future__ import annotations

import os
import threading
import time
from typing import TYPE_CHECKING

import numpy as np
import viser

from wbc.exceptions import ConfigError
from wbc.viz.live_source import LiveLogSource
from wbc.viz.viewer import MAX_FRAME_RATE, Viewer

if TYPE_CHECKING:
    from wbc.scenarios import Experiment
    from wbc.sim import Hdf5Logger
    from wbc.sim.world import World


class LiveViewer:
    """A 3D web view of the run recorded by ``logger``, updated at most ``max_frame_rate`` Hz.

    The server starts at construction (see :attr:`url`); the scene is built as soon as
    the logger has recorded its first row.

    Args:
        logger: the run's :class:`wbc.sim.Hdf5Logger` (an observer of the same run).
        port: port of the web server (the next free one if taken).
        host: interface to listen on.
        max_frame_rate: highest drawing rate [Hz].
        max_share: largest fraction of the run's wall time spent drawing, in (0, 1].
        record: the viewer runs ``logger`` itself (its ``init`` and ``update``, never
            ``finish``): for a logger that is no other observer of the run.
        name: observer name.

    Attributes:
        overhead: time spent in :meth:`update` at each step [s], drawing included.
    """

    def __init__(
        self,
        logger: Hdf5Logger,
        *,
        port: int = 8080,
        host: str = "0.0.0.0",
        max_frame_rate: float = MAX_FRAME_RATE,
        max_share: float = 0.1,
        record: bool = False,
        name: str = "viewer",
    ) -> None:
        if not max_frame_rate > 0.0:
            raise ConfigError(f"max_frame_rate must be positive, got {max_frame_rate}")
        if not 0.0 < max_share <= 1.0:
            raise ConfigError(f"max_share must be in (0, 1], got {max_share}")
        self.logger = logger
        self.record = record
        self.source = LiveLogSource(logger)
        self.name = name
        self.server = viser.ViserServer(host=host, port=port, label="wbc (live)", verbose=False)
        self.viewer: Viewer | None = None
        self.period = 1.0 / float(max_frame_rate)
        self.max_share = float(max_share)
        self.overhead: list[float] = []
        self._next_frame = -np.inf

    @classmethod
    def for_experiment(cls, experiment: Experiment, **options) -> LiveViewer:
        """A viewer of ``experiment``'s run recording its own copy of the runner's series.

        The run's logger is created inside :meth:`Experiment.run`, out of an observer's
        reach: this viewer records the same channels (``add_run_channels``) in a logger of
        its own, which costs one more logger update per step (:attr:`overhead`). The
        static datasets written at the end of a run (footsteps, events) are not shown live.
        """
        from wbc.scenarios.recording import add_run_channels
        from wbc.sim import Hdf5Logger

        logger = Hdf5Logger(os.devnull, frames=experiment.config.outputs.frames)
        add_run_channels(logger, experiment)
        return cls(logger, record=True, **options)

    @property
    def url(self) -> str:
        return f"http://localhost:{self.server.get_port()}"

    def _build(self) -> None:
        if self.viewer is None and self.source.ready and self.source.rows > 0:
            self.viewer = Viewer(self.source, server=self.server, live=True)
            self._next_frame = time.monotonic() + self.period

    def init(self, world: World, timeline: np.ndarray) -> None:
        self.overhead = []
        if self.record:
            self.logger.init(world, timeline)
        self.source.attach(world)
        self._build()

    def update(self, dt: float) -> None:
        start = time.perf_counter()
        if self.record:
            self.logger.update(dt)
        if self.viewer is None:
            self._build()
        elif time.monotonic() >= self._next_frame:
            begin = time.monotonic()
            self.viewer.draw_frame()
            drawing = time.monotonic() - begin
            self._next_frame = begin + max(self.period, drawing / self.max_share)
        self.overhead.append(time.perf_counter() - start)

    def finish(self) -> None:
        """The run ended: draw its last row, then keep replaying it in the background."""
        if self.viewer is not None:
            self.viewer.draw_frame()
            self.viewer.start()

    def serve_forever(self) -> None:
        """Block, serving the replay, until interrupted (Ctrl-C); then close."""
        try:
            threading.Event().wait()
        except KeyboardInterrupt:
            pass
        finally:
            self.close()

    def close(self) -> None:
        """Stop drawing and serving."""
        if self.viewer is not None:
            self.viewer.stop()
        self.server.stop()
