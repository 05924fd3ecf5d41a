"""The viewer: every overlay drawn from its row, missing data shown as such, replay in real time."""

from __future__ import annotations

import threading
import time

import h5py
import numpy as np
import pytest

from tests.viz.conftest import free_port
from wbc.viz import Hdf5LogSource, Viewer
from wbc.viz.balance_overlays import DISC_THICKNESS, ComOverlay, SupportPolygonOverlay, ZmpOverlay
from wbc.viz.contact_overlays import ContactForcesOverlay, ContactPointsOverlay
from wbc.viz.geometry import force_arrow_segments, polygon_outline_segments, split_pose
from wbc.viz.overlay import ACTIVE_GREEN
from wbc.viz.panels import read_metrics
from wbc.viz.scene_overlays import ObjectsOverlay
from wbc.viz.task_overlays import FootstepsOverlay, TargetsOverlay

FLOAT32 = 1e-6  # [m] viser keeps scene data in float32


@pytest.fixture
def open_viewer():
    viewers: list[Viewer] = []

    def make(path, **options) -> Viewer:
        viewer = Viewer(Hdf5LogSource(path), host="127.0.0.1", port=free_port(), **options)
        viewers.append(viewer)
        return viewer

    yield make
    for viewer in viewers:
        viewer.close()


def overlay(viewer: Viewer, kind: type):
    return next(o for o in viewer.overlays if isinstance(o, kind))


def test_standing_run_draws_every_overlay_from_the_row(open_viewer, standing_log, icub):
    viewer = open_viewer(standing_log, metrics=read_metrics(standing_log))
    series = viewer.source.series
    assert [o.label for o in viewer.overlays if not o.available] == ["footsteps"]
    assert viewer.controls.toggles["footsteps"].disabled
    assert viewer.controls.toggles["footsteps"].label == "footsteps (no data)"
    row = viewer.source.rows - 1
    viewer.show_row(row)

    positions, quaternions = viewer.robot.pose.link_poses(series["q"][row])
    for node, position, wxyz in zip(viewer.robot.link_nodes, positions, quaternions):
        np.testing.assert_allclose(node.position, position, atol=1e-12)
        np.testing.assert_allclose(node.wxyz, wxyz, atol=1e-12)

    forces = overlay(viewer, ContactForcesOverlay)
    contacts = [f"constraints/{side}f{corner}" for side in "lr" for corner in "1234"]
    points = np.array([series[f"{c}/point"][row] for c in contacts])
    expected, shown = force_arrow_segments(
        points, np.array([series[f"{c}/force"][row] for c in contacts]), 0.005
    )
    assert forces.arrows.visible and shown.size == 8
    np.testing.assert_allclose(forces.arrows.points, expected, atol=FLOAT32)
    # standing still, the arrows' heights add up to the weight at 5 mm/N (≈ 1.6 m for 33 kg)
    heights = np.diff(forces.arrows.points[:, :, 2], axis=1)
    assert heights.sum() / 0.005 == pytest.approx(icub.total_mass * 9.81, rel=0.01)

    cloud = overlay(viewer, ContactPointsOverlay).cloud
    np.testing.assert_allclose(cloud.points, points, atol=FLOAT32)
    assert np.all(cloud.colors == ACTIVE_GREEN)  # every foot corner is in contact

    com = overlay(viewer, ComOverlay)
    np.testing.assert_allclose(com.marker.position, series["com"][row], atol=1e-12)
    ground = [*series["com"][row][:2], DISC_THICKNESS / 2]
    np.testing.assert_allclose(com.projection.position, ground)
    zmp = overlay(viewer, ZmpOverlay)
    assert zmp.marker.visible
    np.testing.assert_allclose(zmp.marker.position[:2], series["zmp"][row][:2], atol=1e-12)
    outline = overlay(viewer, SupportPolygonOverlay).outline
    np.testing.assert_allclose(
        outline.points, polygon_outline_segments(series["support_polygon"][row], 1e-3), atol=FLOAT32
    )

    targets = overlay(viewer, TargetsOverlay).goal_nodes
    assert set(targets) == {"com", "r_hand"}  # the posture task has no goal to draw
    position, wxyz = split_pose(series["control/tasks/r_hand/goal"][row])
    np.testing.assert_allclose(targets["r_hand"].position, position, atol=1e-12)
    np.testing.assert_allclose(targets["r_hand"].wxyz, wxyz, atol=1e-12)
    np.testing.assert_allclose(targets["com"].position, series["control/tasks/com/goal"][row])

    box = overlay(viewer, ObjectsOverlay)
    assert box.available and not box.notes
    position, wxyz = split_pose(series["frames/box"][row])
    np.testing.assert_allclose(box.nodes["box"].position, position, atol=1e-12)
    np.testing.assert_allclose(box.nodes["box"].wxyz, wxyz, atol=1e-12)
    weights = viewer.panels.weights
    assert weights.names == ("com", "posture", "r_hand")
    assert viewer.controls.readout.content == f"t = {series['timeline'][row]:.3f} s · row 31 / 31"


def test_first_row_has_no_force_and_no_zmp(open_viewer, standing_log):
    viewer = open_viewer(standing_log)
    viewer.show_row(0)
    assert not overlay(viewer, ContactForcesOverlay).arrows.visible  # row 0: no step, no force yet
    assert not overlay(viewer, ZmpOverlay).marker.visible  # NaN: no contact loaded yet
    assert overlay(viewer, ComOverlay).marker.visible


def test_force_scale_control_scales_the_arrows(open_viewer, standing_log):
    viewer = open_viewer(standing_log)
    forces = overlay(viewer, ContactForcesOverlay)
    viewer.show_row(10)
    default = np.diff(forces.arrows.points, axis=1).copy()
    viewer.controls.force_scale.value = 10.0  # [mm/N], twice the default
    viewer.show_row(10)
    np.testing.assert_allclose(np.diff(forces.arrows.points, axis=1), 2 * default, rtol=1e-5)


def test_an_older_log_shows_what_it_has_and_says_what_it_lacks(open_viewer, edited_log):
    def strip(file: h5py.File) -> None:
        for group in ("control", "com", "zmp", "support_polygon", "scene", "events"):
            del file[group]

    viewer = open_viewer(edited_log(strip))
    unavailable = {o.label: o.missing for o in viewer.overlays if not o.available}
    assert unavailable == {
        "objects": ("scene/objects",), "CoM": ("com",), "ZMP": ("zmp",),
        "support polygon": ("support_polygon",), "task targets": ("control/tasks",),
        "footsteps": ("walking/footsteps",),
    }
    for label in unavailable:
        assert viewer.controls.toggles[label].disabled
    assert not viewer.controls.toggles["contact forces"].disabled
    for row in range(viewer.source.rows):
        viewer.show_row(row)
    assert viewer.robot is not None and overlay(viewer, ContactForcesOverlay).arrows.visible
    assert viewer.panels.weights.names == ()


def test_decision_interests_are_bars_when_the_log_has_them(open_viewer, edited_log):
    def decide(file: h5py.File) -> None:
        rows = len(file["timeline"])
        file["decision/walk/interest"] = np.linspace(0.0, 1.0, rows)
        file["decision/grasp/interest"] = np.full(rows, 0.25)

    viewer = open_viewer(edited_log(decide))
    assert viewer.panels.interests is not None
    assert viewer.panels.interests.names == ("grasp", "walk")
    viewer.show_row(15)
    content = viewer.panels.interests.html.content
    assert "width:25.0%" in content and "width:50.0%" in content  # interests in [0, 1]: full = 1


def replay(viewer: Viewer, start: float) -> float:
    """Play from log time ``start`` to the end at the clock's speed; the wall time it took [s]."""
    viewer.clock.seek(start)
    viewer.stats.__init__()
    stop = threading.Event()
    loop = threading.Thread(target=viewer.run, args=(stop,))
    begin = time.monotonic()
    viewer.play()
    loop.start()
    last = viewer.source.rows - 1
    while viewer.shown_row != last and time.monotonic() - begin < 60.0:
        time.sleep(0.005)
    elapsed = time.monotonic() - begin
    stop.set()
    loop.join()
    return elapsed


def check_real_time(viewer: Viewer, span: float, elapsed: float) -> None:
    """The replay of ``span`` log seconds at speed 1 ended on time, at ≤ 30 frames a second,
    each frame showing the row of its time (rows dropped, never a queue of frames)."""
    stats = viewer.stats
    frames = len(stats.wall)
    dt = 0.01
    assert elapsed == pytest.approx(span, abs=0.1)
    assert frames <= 30.0 * elapsed + 2
    assert frames >= 0.8 * 30.0 * elapsed  # it kept up: frames were not skipped for lack of time
    lags = np.array(stats.lag)
    durations = np.array(stats.duration)
    assert np.all(lags <= dt + durations + 0.02), f"largest lag {lags.max():.4f} s"
    rows_per_frame = np.diff(stats.rows)
    assert np.median(rows_per_frame) == pytest.approx(100 / 30, abs=1.0)
    print(f"\nreplay of {span:g} s: {frames} frames in {elapsed:.3f} s, drawing median "
          f"{1e3 * np.median(durations):.2f} ms (max {1e3 * durations.max():.2f}), lag median "
          f"{1e3 * np.median(lags):.1f} ms (max {1e3 * lags.max():.1f})")


def test_walking_replay_keeps_up_with_real_time(open_viewer, walking_run):
    """3 s of the 10 s walking log (38 DoF, 40 frames) at speed 1."""
    viewer = open_viewer(walking_run / "log.h5")
    assert viewer.source.rows == 1001 and viewer.source.series["q"].shape[1] == 39
    assert overlay(viewer, FootstepsOverlay).available
    check_real_time(viewer, 3.0, replay(viewer, 7.0))


@pytest.mark.slow
def test_whole_walking_log_replays_in_real_time(open_viewer, walking_run):
    viewer = open_viewer(walking_run / "log.h5")
    check_real_time(viewer, 10.0, replay(viewer, 0.0))
