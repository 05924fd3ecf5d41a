"""The live viewer: the newest row drawn during the run, at ≤ 30 Hz and ≤ 10 % of the run's time."""

from __future__ import annotations

import time

import numpy as np
import pytest

from tests.lqp.conftest import foot_contacts, standing_configuration, standing_world
from tests.viz.conftest import STANDING_DURATION, free_port
from wbc.exceptions import ConfigError
from wbc.lqp import LQPController
from wbc.model import RobotModel
from wbc.model.resources import data_dir
from wbc.sim import Hdf5Logger, simulate
from wbc.solvers import SolverSettings
from wbc.tasks import JointTask
from wbc.viz import LiveViewer

DT = 0.01


class Stopwatch:
    """An observer timing the run from the first step to the last [s] (inits excluded)."""

    def init(self, world, timeline) -> None:
        self.start = None

    def update(self, dt: float) -> None:
        if self.start is None:
            self.start = time.perf_counter()
        self.end = time.perf_counter()

    def finish(self) -> None:
        pass


def check_overhead(viewer: LiveViewer, wall: float, steps: int, min_frames: int,
                   per_step: float) -> None:
    """≤ 30 frames a second, drawing ≤ max_share of the run (give or take a frame), and
    otherwise at most ``per_step`` [s] a step."""
    overhead = np.array(viewer.overhead)
    # the first frame (at build) and the last (at finish) are drawn outside the run's steps
    drawing = np.array(viewer.viewer.stats.duration[1:-1])
    frames = drawing.size
    assert overhead.size == steps
    assert min_frames <= frames <= 30.0 * wall + 1
    assert drawing.sum() <= viewer.max_share * wall + drawing.max()
    others = overhead.sum() - drawing.sum()
    assert others <= steps * per_step
    share = 100 * drawing.sum() / wall
    print(f"\nlive view: {frames} frames in {wall:.2f} s of run, drawing "
          f"{1e3 * drawing.sum():.0f} ms ({share:.1f} % of the run, median "
          f"{1e3 * np.median(drawing):.2f} ms a frame), other work {1e6 * others / steps:.0f} µs "
          f"a step; overhead per step mean {1e6 * overhead.mean():.0f} µs, "
          f"{100 * overhead.sum() / wall:.1f} % of the run")


def test_live_view_follows_the_run_without_slowing_it(tmp_path):
    model = RobotModel.icub()
    q0 = standing_configuration(model)
    controller = LQPController(model, [JointTask("posture", kp=10.0, weight=1.0)], foot_contacts(),
                               settings=SolverSettings(backend="daqp"), dt=DT)
    world, _, _ = standing_world(model, controller, q0)
    logger = Hdf5Logger(tmp_path / "log.h5", frames=["l_sole", "r_sole"])
    viewer = LiveViewer(logger, port=free_port(), host="127.0.0.1")
    watch = Stopwatch()
    steps = 150
    try:
        simulate(world, np.arange(steps + 1) * DT, [logger, viewer, watch])
        assert viewer.viewer is not None and viewer.viewer.live
        assert viewer.viewer.shown_row == logger.rows - 1 == steps  # the last row, once finished
        robot = viewer.viewer.robot
        positions, _ = robot.pose.link_poses(logger.series["q"][steps])
        for node, position in zip(robot.link_nodes, positions):
            # within what is not sent again (1 µm), and what viser itself takes as unchanged (1e-5)
            np.testing.assert_allclose(node.position, position, rtol=1e-5, atol=1e-6)
        rows = np.array(viewer.viewer.stats.rows)
        assert np.all(np.diff(rows) > 0)  # always the newest row: forward, skipping rows
        check_overhead(viewer, watch.end - watch.start, steps, min_frames=3, per_step=20e-6)
        # once the run is over, Play replays it from the start (the view stops following)
        viewer.viewer.play()
        time.sleep(0.3)
        assert 10 <= viewer.viewer.shown_row <= 80
        assert not viewer.viewer.controls.requests.follow
        assert viewer.viewer.controls.follow.value is False
    finally:
        viewer.close()


def test_live_view_of_an_experiment_records_the_runners_series(tmp_path):
    """``wbc run --view``: the viewer records the runner's channels in a logger of its own."""
    from wbc.scenarios import Experiment

    experiment = Experiment.from_file(data_dir("configs") / "standing.yaml",
                                      {"duration": STANDING_DURATION})
    viewer = LiveViewer.for_experiment(experiment, port=free_port(), host="127.0.0.1")
    watch = Stopwatch()
    try:
        experiment.run(tmp_path, observers=[viewer, watch], plots=False)
        source = viewer.source
        assert source.rows == 31 and viewer.viewer.shown_row == 30
        assert viewer.viewer.panels.weights.names == ("posture",)
        assert source.attrs["experiment"] == "standing"
        unavailable = [o.label for o in viewer.viewer.overlays if not o.available]
        assert unavailable == ["objects", "task targets", "footsteps"]
        from wbc.viz import Hdf5LogSource

        written = Hdf5LogSource(tmp_path / "log.h5")  # the run's own log, by the runner's logger
        np.testing.assert_allclose(source.series["com"], written.series["com"], atol=1e-12)
        np.testing.assert_allclose(source.series["q"], written.series["q"], atol=1e-12)
        # besides drawing, the viewer's own logger records the runner's channels every step
        check_overhead(viewer, watch.end - watch.start, 30, min_frames=1, per_step=1e-3)
    finally:
        viewer.close()


def test_rates_are_checked():
    with pytest.raises(ConfigError, match="max_share"):
        LiveViewer(Hdf5Logger("unused.h5"), port=free_port(), host="127.0.0.1", max_share=0.0)


def test_live_view_reads_the_runs_own_log(tmp_path):
    """``wbc run --view``: the viewer is built on the run's logger, no second recording."""
    from wbc.scenarios import Experiment

    experiment = Experiment.from_file(data_dir("configs") / "standing.yaml",
                                      {"duration": STANDING_DURATION})
    made = []

    def live_view(logger):
        made.append(LiveViewer(logger, port=free_port(), host="127.0.0.1"))
        return made[-1]

    try:
        experiment.run(tmp_path, viewers=[live_view], plots=False)
        viewer = made[0]
        assert not viewer.record and viewer.source.rows == 31 and viewer.viewer.shown_row == 30
        from wbc.viz import Hdf5LogSource

        written = Hdf5LogSource(tmp_path / "log.h5")
        np.testing.assert_array_equal(viewer.source.series["q"], written.series["q"])
    finally:
        for viewer in made:
            viewer.close()
    with pytest.raises(ConfigError, match="live view reads the run's log"):
        Experiment.from_file(data_dir("configs") / "standing.yaml",
                             {"duration": STANDING_DURATION}).run(None, viewers=[live_view])
