"""The plots of a log written by ``wbc run configs/standing.yaml --duration 0.3 --out DIR``."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tests.plots.conftest import assert_drawn
from wbc.cli import main
from wbc.exceptions import MissingDataError
from wbc.model import RobotModel
from wbc.plots import (
    DPI,
    FIGURE_SIZE,
    RunLog,
    com_zmp,
    com_zmp_figure,
    contact_forces_figure,
    make_plots,
    torques,
    torques_figure,
    weights_figure,
)

CONFIG = Path(__file__).resolve().parents[2] / "configs" / "standing.yaml"
#: What the standing experiment has data for (only floor contacts: no distance to draw).
DRAWN = ["com_zmp", "contact_forces", "torques", "weights"]
SIZES = {"torques": torques.SIZE, "com_zmp": com_zmp.SIZE}


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("run") / "standing"
    assert main(["run", str(CONFIG), "--duration", "0.3", "--out", str(out), "--quiet"]) == 0
    return out


def test_the_run_writes_every_plot_its_log_has_data_for(run_dir):
    assert sorted(p.stem for p in (run_dir / "plots").iterdir()) == DRAWN
    for kind in DRAWN:
        assert_drawn(run_dir / "plots" / f"{kind}.png", SIZES.get(kind, FIGURE_SIZE), DPI)
    with pytest.raises(MissingDataError, match=r"plot 'distances'.*/distances/<name>"):
        make_plots(run_dir / "log.h5", run_dir / "again", ["distances"])


def test_runner_log_figures_carry_its_data(run_dir):
    with RunLog(run_dir / "log.h5") as log:
        assert log.experiment == "standing"
        tau, com, zmp = log.series("/control/tau"), log.series("/com"), log.series("/zmp")
        figures = {"torques": torques_figure(log), "weights": weights_figure(log),
                   "com_zmp": com_zmp_figure(log), "contact_forces": contact_forces_figure(log)}
    assert sum(len(ax.get_lines()) for ax in figures["torques"].axes) == tau.shape[1] == 32
    posture = {line.get_label(): line for line in figures["weights"].axes[0].get_lines()}
    np.testing.assert_array_equal(posture["posture"].get_ydata(), 1.0)  # the file's weight
    # standing still, the ZMP is the CoM's ground projection (measured: 7e-5 m apart)
    assert np.abs(zmp[1:, :2] - com[1:, :2]).max() < 1e-3
    feet = [line for line in figures["contact_forces"].axes[0].get_lines()
            if "simulator" in line.get_label()]
    carried = sum(line.get_ydata() for line in feet)
    weight = RobotModel.icub().total_mass * 9.81  # the metric weight_error: 7e-5
    np.testing.assert_allclose(carried, weight, rtol=1e-3)
