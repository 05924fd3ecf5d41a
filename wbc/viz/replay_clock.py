"""Log time as a function of wall-clock time: play, pause, speed and seek, dropping frames.

Playing at speed s from log time t₀ started at wall time w₀, the log time at wall time
w is t₀ + s (w − w₀), clamped to the log's end (where playback pauses). A viewer draws,
at each of its frames, the last row at or before that time: when drawing takes longer
than the rows' spacing, the rows in between are skipped, so the picture never lags
behind the clock (no backlog), whatever the drawing cost.
"""

from __future__ import annotations

import time
from collections.abc import Callable

from wbc.exceptions import ConfigError

MAX_SPEED = 100.0


def check_speed(speed: float) -> float:
    """``speed`` as a float in (0, MAX_SPEED], or raise naming it."""
    speed = float(speed)
    if not 0.0 < speed <= MAX_SPEED:
        raise ConfigError(f"replay speed must be in (0, {MAX_SPEED:g}], got {speed}")
    return speed


class ReplayClock:
    """Log time [s] over a log spanning [``start``, ``end``], paused at ``start`` initially.

    Args:
        start, end: first and last log times [s].
        speed: log seconds per wall-clock second.
        wall_clock: source of wall-clock time [s] (``time.monotonic``; a test passes a fake).
    """

    def __init__(
        self, start: float, end: float, speed: float = 1.0,
        wall_clock: Callable[[], float] = time.monotonic,
    ) -> None:
        if not end >= start:
            raise ConfigError(f"replay: the log must end ({end} s) after it starts ({start} s)")
        self.start, self.end = float(start), float(end)
        self._speed = check_speed(speed)
        self._wall_clock = wall_clock
        self._anchor_log = self.start
        self._anchor_wall = wall_clock()
        self._playing = False

    @property
    def playing(self) -> bool:
        """Whether log time advances (False once the end is reached)."""
        self.time()
        return self._playing

    @property
    def speed(self) -> float:
        return self._speed

    @speed.setter
    def speed(self, value: float) -> None:
        self._reanchor()
        self._speed = check_speed(value)

    def time(self) -> float:
        """Log time now [s]; reaching the end pauses there."""
        if not self._playing:
            return self._anchor_log
        t = self._anchor_log + self._speed * (self._wall_clock() - self._anchor_wall)
        if t >= self.end:
            self._anchor_log, self._playing = self.end, False
            return self.end
        return t

    def _reanchor(self) -> None:
        self._anchor_log = self.time()
        self._anchor_wall = self._wall_clock()

    def play(self) -> None:
        """Advance from the current time (from the start again if at the end)."""
        self._reanchor()
        if self._anchor_log >= self.end:
            self._anchor_log = self.start
        self._playing = True

    def pause(self) -> None:
        self._reanchor()
        self._playing = False

    def seek(self, t: float) -> None:
        """Jump to log time ``t`` [s] (clamped to the log), keeping play or pause."""
        self._reanchor()
        self._anchor_log = min(max(float(t), self.start), self.end)

    def extend(self, end: float) -> None:
        """The log grew (live run): its last time is now ``end`` [s]."""
        self.end = max(self.end, float(end))
