"""Run logs for the viewer tests, written by ``wbc run`` (the experiment runner).

* ``standing_run``: ``configs/standing.yaml`` for 0.3 s with a fixed box beside the robot
  and, besides the posture, a CoM task and a right-hand frame task moving its goal 5 cm
  forward and up (so that task targets are logged and the arm moves).
* ``walking_run``: ``walking`` for 10 s (1001 rows at dt 0.01, 38 DoF) recording 40 frames,
  the replay timing case.
* ``edited_log``: a copy of the standing log changed by a function of the open file (to
  remove groups, as an older log would lack them).
"""

from __future__ import annotations

import json
import shutil
import socket
from collections.abc import Callable
from pathlib import Path

import h5py
import pytest

from wbc.cli import main
from wbc.model.resources import data_dir

STANDING_DURATION = 0.3  # [s]
WALKING_DURATION = 10.0  # [s]
BOX = {"name": "box", "geometry": {"kind": "box", "size": [0.3, 0.3, 0.3]},
       "pose": {"position": [0.0, 0.45, 0.15]}, "rgba": [0.8, 0.5, 0.2, 1.0]}
TASKS = [
    {"name": "posture", "type": "joint", "kp": 10.0, "weight": 1.0},
    {"name": "com", "type": "com", "kp": 10.0, "weight": 1.0},
    {"name": "r_hand", "type": "frame", "frame": "r_hand_palm", "kp": 10.0, "weight": 0.5,
     "target": {"position": [-0.05, 0.0, 0.05], "relative": True, "duration": STANDING_DURATION}},
]
#: Frames recorded in the walking log besides the contact points' (40 in all).
LINK_FRAMES = [
    "l_sole", "r_sole", "l_hand_palm", "r_hand_palm", "head", "chest", "root_link", "torso_1",
    "neck_1", "neck_2", "l_hip_1", "r_hip_1", "l_hip_2", "r_hip_2", "l_upper_leg", "r_upper_leg",
    "l_lower_leg", "r_lower_leg", "l_ankle_1", "r_ankle_1", "l_foot", "r_foot", "l_shoulder_1",
    "r_shoulder_1", "l_shoulder_2", "r_shoulder_2", "l_upper_arm", "r_upper_arm", "l_forearm",
    "r_forearm", "l_hand", "r_hand",
]


def free_port() -> int:
    """A TCP port free on this machine now."""
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def wbc_run(config: str, out: Path, duration: float, *settings: str) -> Path:
    """``wbc run CONFIG --duration D --out OUT --no-plots --quiet [--set K=V ...]``: the folder."""
    arguments = ["run", config, "--duration", str(duration), "--out", str(out), "--no-plots",
                 "--quiet"]
    for setting in settings:
        arguments += ["--set", setting]
    status = main(arguments)
    assert status == 0, f"wbc run {config} failed ({status}): see {out / 'metrics.json'}"
    return out


@pytest.fixture(scope="session")
def standing_run(tmp_path_factory) -> Path:
    """Folder of the standing run: ``log.h5`` and ``metrics.json``."""
    return wbc_run(
        str(data_dir("configs") / "standing.yaml"), tmp_path_factory.mktemp("standing"),
        STANDING_DURATION, f"environment.objects={json.dumps([BOX])}", f"tasks={json.dumps(TASKS)}",
    )


@pytest.fixture(scope="session")
def standing_log(standing_run) -> Path:
    return standing_run / "log.h5"


@pytest.fixture(scope="session")
def walking_run(tmp_path_factory) -> Path:
    return wbc_run("walking", tmp_path_factory.mktemp("walking"), WALKING_DURATION,
                   f"outputs.frames={json.dumps(LINK_FRAMES)}")


@pytest.fixture
def edited_log(standing_log, tmp_path) -> Callable[[Callable[[h5py.File], None]], Path]:
    """``edit(change) -> path``: a copy of the standing log changed by ``change(file)``."""

    def edit(change: Callable[[h5py.File], None]) -> Path:
        path = tmp_path / "edited" / "log.h5"
        path.parent.mkdir(exist_ok=True)
        shutil.copy(standing_log, path)
        with h5py.File(path, "r+") as file:
            change(file)
        return path

    return edit
