"""The replay clock: log time from wall-clock time, dropping the rows a slow frame skips."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.exceptions import ConfigError
from wbc.viz.replay_clock import ReplayClock


class FakeWallClock:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


@pytest.fixture
def wall() -> FakeWallClock:
    return FakeWallClock()


def test_paused_clock_stays_and_playing_clock_follows_wall_time_at_its_speed(wall):
    clock = ReplayClock(0.0, 10.0, speed=2.0, wall_clock=wall)
    wall.now += 5.0
    assert clock.time() == 0.0 and not clock.playing
    clock.play()
    wall.now += 1.25
    assert clock.time() == pytest.approx(2.5)
    clock.speed = 0.5  # from here on, half a log second per second
    wall.now += 1.0
    assert clock.time() == pytest.approx(3.0)
    clock.pause()
    wall.now += 3.0
    assert clock.time() == pytest.approx(3.0)


def test_clock_stops_at_the_end_and_play_restarts_from_the_start(wall):
    clock = ReplayClock(0.5, 1.5, wall_clock=wall)
    clock.play()
    wall.now += 7.0
    assert clock.time() == 1.5 and not clock.playing
    clock.play()
    wall.now += 0.25
    assert clock.time() == pytest.approx(0.75)


def test_seek_clamps_to_the_log_and_keeps_playing(wall):
    clock = ReplayClock(0.0, 2.0, wall_clock=wall)
    clock.seek(5.0)
    assert clock.time() == 2.0
    clock.seek(-1.0)
    assert clock.time() == 0.0
    clock.play()
    wall.now += 0.25
    clock.seek(1.0)
    wall.now += 0.5
    assert clock.playing and clock.time() == pytest.approx(1.5)


def test_a_slow_frame_skips_rows_instead_of_queueing_them(wall):
    """Frames drawn at 30 Hz, one of them taking 0.2 s: the next frame shows the row of its
    own time (20 rows later, at dt 0.01), and every frame's row is at most one row behind."""
    timeline = np.arange(1001) * 0.01
    clock = ReplayClock(timeline[0], timeline[-1], wall_clock=wall)
    clock.play()
    shown = []
    for frame in range(30):
        wall.now += 0.2 if frame == 10 else 1 / 30
        t = clock.time()
        row = int(np.searchsorted(timeline, t, side="right")) - 1
        shown.append(row)
        assert 0.0 <= t - timeline[row] < 0.01 + 1e-12  # never more than a row behind the clock
    jumps = np.diff(shown)  # jumps[9]: from frame 9 to the slow frame 10
    assert jumps[9] == 20  # 0.2 s of log passed: 19 rows dropped, none queued
    assert set(np.delete(jumps, 9)) <= {3, 4}  # otherwise 100/30 rows per frame
    assert shown[-1] == 116  # 29/30 + 0.2 s after the start: the clock did not fall behind


def test_speed_and_span_are_checked():
    with pytest.raises(ConfigError, match="speed"):
        ReplayClock(0.0, 1.0, speed=0.0)
    with pytest.raises(ConfigError, match="end"):
        ReplayClock(1.0, 0.0)
