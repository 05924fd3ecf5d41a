"""The 3D web view of a run log: the robot, the overlays, the controls and the frame loop.

Everything drawn comes from one row of the log: :meth:`Viewer.show_row` poses the robot
from ``/q`` and updates every overlay in one atomic batch of messages. The frame loop
(:meth:`Viewer.draw_frame`, at most :data:`MAX_FRAME_RATE` a second) picks the row of the
replay clock's time — or the newest row when following a live run — and draws it only
if it changed; rows between two frames are dropped, never queued.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
import viser

from wbc.exceptions import ConfigError
from wbc.model.resources import data_dir
from wbc.viz.balance_overlays import ComOverlay, SupportPolygonOverlay, ZmpOverlay
from wbc.viz.contact_overlays import ContactForcesOverlay, ContactPointsOverlay
from wbc.viz.controls import Controls
from wbc.viz.log_source import RUNNER_GROUPS, LogSource
from wbc.viz.overlay import Overlay
from wbc.viz.panels import InfoPanels
from wbc.viz.replay_clock import ReplayClock
from wbc.viz.robot_view import RobotView
from wbc.viz.scene_overlays import FloorOverlay, ObjectsOverlay
from wbc.viz.task_overlays import FootstepsOverlay, TargetsOverlay

MAX_FRAME_RATE = 30.0  # [Hz]
OVERLAYS: tuple[type[Overlay], ...] = (
    FloorOverlay, ObjectsOverlay, ContactPointsOverlay, ContactForcesOverlay, ComOverlay,
    ZmpOverlay, SupportPolygonOverlay, TargetsOverlay, FootstepsOverlay,
)


@dataclass
class FrameStats:
    """Per drawn frame: wall time [s], drawing duration [s], lag of the picture [s].

    The lag is the replay clock's log time when the frame is on its way minus the time
    of the row drawn: below one row spacing plus one drawing duration when no frame
    is queued behind another.
    """

    wall: list[float] = field(default_factory=list)
    duration: list[float] = field(default_factory=list)
    lag: list[float] = field(default_factory=list)
    rows: list[int] = field(default_factory=list)


def resolve_urdf(source: LogSource) -> tuple[object | None, str | None]:
    """(URDF path, None) of the log's robot, or (None, why it cannot be drawn).

    A path that does not exist here (log recorded elsewhere) falls back to the bundled
    description of the same file name.
    """
    path = source.urdf_path
    if path is None:
        return None, "robot: the log has no urdf_path attribute"
    if path.is_file():
        return path, None
    bundled = data_dir("robots") / path.name
    if bundled.is_file():
        return bundled, None
    return None, f"robot: its description {str(path)!r} is not on this machine"


class Viewer:
    """A viser server showing ``source``, replayed from its start or following a live run.

    Args:
        source: the log (a finished file or a running simulation's logger).
        server: a running viser server, or None to start one on ``host``:``port``.
        speed: replay speed (log seconds per second).
        metrics: the run's metrics (``metrics.json``), shown in a panel.
        live: follow the newest row as the log grows.
    """

    def __init__(
        self,
        source: LogSource,
        *,
        server: viser.ViserServer | None = None,
        host: str = "0.0.0.0",
        port: int = 8080,
        speed: float = 1.0,
        metrics: Mapping | None = None,
        live: bool = False,
    ) -> None:
        if source.rows < 1:
            raise ConfigError("the log has no row to show yet")
        self.source = source
        self.live = live
        self.server = server or viser.ViserServer(host=host, port=port, label="wbc", verbose=False)
        self.server.initial_camera.position = (-1.5, -1.1, 1.1)
        self.server.initial_camera.look_at = (0.0, 0.0, 0.4)
        self.server.initial_camera.up = (0.0, 0.0, 1.0)
        notes = [f"/{group}: {RUNNER_GROUPS[group]}" for group in source.missing_groups()]
        urdf_path, robot_problem = resolve_urdf(source)
        self.robot = None
        if urdf_path is not None:
            self.robot = RobotView(self.server, urdf_path, source.joint_names)
        if robot_problem:
            notes.insert(0, robot_problem)
        self.overlays = [overlay(self.server, source) for overlay in OVERLAYS]
        notes += [note for overlay in self.overlays for note in overlay.notes]
        self._forces = next(o for o in self.overlays if isinstance(o, ContactForcesOverlay))
        timeline = source.timeline
        # the slider's step: the run's dt (known before the rows of a live run), else the rows'
        spacing = float(np.median(np.diff(timeline))) if timeline.size > 1 else 0.01
        dt = float(source.attrs.get("dt", spacing))
        self.clock = ReplayClock(timeline[0], timeline[-1], speed)
        self.controls = Controls(
            self.server, self.clock, self.overlays, self.robot, notes, live=live, dt=dt
        )
        self.panels = InfoPanels(self.server, source, metrics)
        self.stats = FrameStats()
        self.shown_row = -1
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self.draw_frame()

    # --- drawing ---------------------------------------------------------------------------

    def show_row(self, row: int) -> None:
        """Draw row ``row`` of the log: robot, overlays, panels and controls."""
        series = self.source.series
        self._forces.metres_per_newton = self.controls.force_scale.value * 1e-3
        t = float(series["timeline"][row])
        with self.server.atomic():
            if self.robot is not None and self.robot.visible:
                self.robot.show(series["q"][row])
            for overlay in self.overlays:
                overlay.show(row)
            self.panels.show(row)
            self.controls.show(row, t, self.source.rows, self.clock.playing)
        self.shown_row = row

    def target_row(self) -> tuple[int, bool]:
        """(row the clock asks for now, whether a redraw was requested), from the GUI state."""
        requests = self.controls.requests
        with requests.lock:
            rows = self.source.rows
            if self.live:
                self.clock.extend(float(self.source.series["timeline"][rows - 1]))
            if self.live and requests.follow:
                row = rows - 1
            else:
                row = self.source.row_at(self.clock.time())
            redraw, requests.redraw = requests.redraw, False
        return row, redraw

    def draw_frame(self) -> bool:
        """Draw the row the clock asks for if it differs from the one shown; True if drawn."""
        row, redraw = self.target_row()
        if row == self.shown_row and not redraw:
            return False
        start = time.perf_counter()
        self.show_row(row)
        end = time.perf_counter()
        self.stats.wall.append(end)
        self.stats.duration.append(end - start)
        self.stats.rows.append(row)
        self.stats.lag.append(self.clock.time() - float(self.source.series["timeline"][row]))
        return True

    # --- frame loop --------------------------------------------------------------------------

    def run(self, stop: threading.Event | None = None) -> None:
        """Draw frames at most :data:`MAX_FRAME_RATE` a second until ``stop`` (or :meth:`stop`)."""
        stop = stop or self._stop
        period = 1.0 / MAX_FRAME_RATE
        next_frame = time.monotonic()
        while not stop.is_set():
            self.draw_frame()
            next_frame = max(next_frame + period, time.monotonic())  # late: drop, do not catch up
            stop.wait(max(0.0, next_frame - time.monotonic()))

    def start(self) -> None:
        """Run the frame loop in a background thread."""
        if self._thread is None or not self._thread.is_alive():
            self._stop.clear()
            self._thread = threading.Thread(target=self.run, name="wbc-viewer", daemon=True)
            self._thread.start()

    def play(self) -> None:
        """Start the replay from the current time (as the Play button does)."""
        with self.controls.requests.lock:
            self.controls.stop_following()
            self.clock.play()

    def stop(self) -> None:
        """Stop the frame loop (the server keeps serving until :meth:`close`)."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join()

    def close(self) -> None:
        self.stop()
        self.server.stop()

    @property
    def url(self) -> str:
        return f"http://localhost:{self.server.get_port()}"
