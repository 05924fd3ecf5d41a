"""The viewer's controls: play/pause, speed, time slider, and a toggle per overlay.

The GUI callbacks run on viser's threads: they only change the viewer's requested state
(:class:`PlaybackRequests`); the viewer's drawing thread applies it at its next frame.
"""

from __future__ import annotations

import threading
from collections.abc import Sequence
from dataclasses import dataclass, field

import viser

from wbc.viz.contact_overlays import METRES_PER_NEWTON
from wbc.viz.overlay import Overlay
from wbc.viz.replay_clock import MAX_SPEED, ReplayClock

TIME_SLIDER_LABEL = "time [s]"


@dataclass
class PlaybackRequests:
    """What the user asked for since the last frame (guarded by ``lock``)."""

    lock: threading.Lock = field(default_factory=threading.Lock)
    redraw: bool = True
    follow: bool = True


class Controls:
    """GUI of a viewer over ``clock``: playback folder, overlay toggles, missing data.

    Args:
        server: the viser server.
        clock: the replay clock the controls drive.
        overlays: the scene overlays (a toggle each; disabled when the log lacks their data).
        robot: the robot's toggle target (anything with ``visible``), None if not drawn.
        missing_notes: lines saying what the log lacks, shown under the toggles.
        live: add a "follow the run" checkbox (the view jumps to each new row).
        dt: spacing of the log's rows [s] (the slider's step).
    """

    def __init__(
        self,
        server: viser.ViserServer,
        clock: ReplayClock,
        overlays: Sequence[Overlay],
        robot,
        missing_notes: Sequence[str],
        *,
        live: bool,
        dt: float,
    ) -> None:
        self.clock = clock
        self.requests = PlaybackRequests(follow=live)
        self._live = live
        with server.gui.add_folder("Playback"):
            self.play_button = server.gui.add_button("Play", icon=viser.Icon.PLAYER_PLAY)
            self.speed = server.gui.add_number(
                "speed", initial_value=clock.speed, min=0.01, max=MAX_SPEED, step=0.01
            )
            self.time_slider = server.gui.add_slider(
                TIME_SLIDER_LABEL, min=clock.start, max=max(clock.end, clock.start + dt),
                step=dt, initial_value=clock.start,
            )
            self.follow = server.gui.add_checkbox("follow the run", True) if live else None
            self.readout = server.gui.add_markdown("")
        with server.gui.add_folder("Overlays"):
            self.toggles: dict[str, viser.GuiCheckboxHandle] = {}
            if robot is not None:
                self._add_toggle(server, "robot", robot, available=True, hint=None)
            for overlay in overlays:
                hint = None if overlay.available else "no data: " + ", ".join(
                    f"/{path}" for path in overlay.missing
                )
                self._add_toggle(server, overlay.label, overlay, overlay.available, hint)
            self.force_scale = server.gui.add_number(
                "force scale [mm/N]", initial_value=1e3 * METRES_PER_NEWTON, min=0.01, max=100.0,
                step=0.1,
            )
            if missing_notes:
                listing = "\n".join(f"- {note}" for note in missing_notes)
                server.gui.add_markdown("**Not in this log:**\n" + listing)
        self._connect()

    def _add_toggle(self, server: viser.ViserServer, label: str, target, available: bool,
                    hint: str | None) -> None:
        shown_label = label if available else f"{label} (no data)"
        checkbox = server.gui.add_checkbox(
            shown_label, available, disabled=not available, hint=hint
        )
        target.visible = available

        @checkbox.on_update
        def _(event: viser.GuiEvent) -> None:
            target.visible = checkbox.value
            self._request_redraw()

        self.toggles[label] = checkbox

    def _request_redraw(self) -> None:
        with self.requests.lock:
            self.requests.redraw = True

    def stop_following(self) -> None:
        """Leave the newest row of a live run for the clock, from the row shown (lock held)."""
        if self.requests.follow:
            self.requests.follow = False
            self.clock.seek(self.time_slider.value)
            if self.follow is not None:
                self.follow.value = False  # its callback ignores the server's own changes

    def _connect(self) -> None:
        @self.play_button.on_click
        def _(event: viser.GuiEvent) -> None:
            with self.requests.lock:
                if self.clock.playing:
                    self.clock.pause()
                else:
                    self.stop_following()
                    self.clock.play()
                self.requests.redraw = True

        @self.speed.on_update
        def _(event: viser.GuiEvent) -> None:
            with self.requests.lock:
                self.clock.speed = self.speed.value

        @self.time_slider.on_update
        def _(event: viser.GuiEvent) -> None:
            if event.client is None:  # the viewer moved the slider itself
                return
            with self.requests.lock:
                self.stop_following()
                self.clock.seek(self.time_slider.value)
                self.requests.redraw = True

        @self.force_scale.on_update
        def _(event: viser.GuiEvent) -> None:
            self._request_redraw()

        if self.follow is not None:
            @self.follow.on_update
            def _(event: viser.GuiEvent) -> None:
                if event.client is None:
                    return
                with self.requests.lock:
                    if self.follow.value:
                        self.requests.follow = True
                        self.clock.pause()
                    else:
                        self.stop_following()
                    self.requests.redraw = True

    def show(self, row: int, t: float, rows: int, playing: bool) -> None:
        """Reflect the drawn row: slider position, readout, play button label."""
        if self._live and t > self.time_slider.max:
            self.time_slider.max = t
        self.time_slider.value = t
        self.readout.content = f"t = {t:.3f} s · row {row + 1} / {rows}"
        label = "Pause" if playing else "Play"
        if self.play_button.label != label:
            self.play_button.label = label
            self.play_button.icon = viser.Icon.PLAYER_PAUSE if playing else viser.Icon.PLAYER_PLAY
