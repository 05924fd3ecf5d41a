"""make_plots: every kind as a PNG of its size with ink, what a log lacks, unknown kinds."""

from __future__ import annotations

import gc

import pytest
from matplotlib.figure import Figure

from tests.plots.conftest import assert_drawn
from wbc.exceptions import ConfigError, MissingDataError, UnknownNameError
from wbc.plots import DPI, FIGURE_SIZE, PLOTS, com_zmp, make_plots, torques

SIZES = {"torques": torques.SIZE, "com_zmp": com_zmp.SIZE}
#: Runner groups absent from a log of the simulator alone.
RUNNER_GROUPS = ("control", "com", "zmp", "support_polygon", "events", "scene")


#: The kinds whose data the standing fixture log has (no board, no decision engine).
FIXTURE_KINDS = ("torques", "weights", "com_zmp", "contact_forces", "distances")


def _figures() -> set[int]:
    gc.collect()
    return {id(obj) for obj in gc.get_objects() if isinstance(obj, Figure)}


def test_every_kind_is_a_png_of_its_size_with_ink(standing_log, tmp_path):
    before = _figures()  # other tests of this worker process may hold figures of their own
    paths = make_plots(standing_log, tmp_path / "plots")
    drawn = [kind for kind in PLOTS if kind in FIXTURE_KINDS]
    assert paths == [tmp_path / "plots" / f"{kind}.png" for kind in drawn]
    for kind, path in zip(drawn, paths):
        assert_drawn(path, SIZES.get(kind, FIGURE_SIZE), DPI)
    assert not _figures() - before  # make_plots leaves none open


def test_kinds_asked_for_are_the_only_ones_drawn(standing_log, tmp_path):
    assert make_plots(standing_log, tmp_path, ["weights", "torques", "weights"]) == [
        tmp_path / "weights.png", tmp_path / "torques.png"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["torques.png", "weights.png"]
    one = tmp_path / "one"
    assert make_plots(standing_log, one, "weights") == [one / "weights.png"]  # a single kind


def test_a_simulator_log_gives_the_kinds_it_has_data_for(edited_log, tmp_path):
    def strip(file):
        for group in RUNNER_GROUPS:
            del file[group]

    log = edited_log(strip)
    assert [p.name for p in make_plots(log, tmp_path)] == ["contact_forces.png", "distances.png"]
    with pytest.raises(MissingDataError, match=r"plot 'com_zmp'.*'/com'") as error:
        make_plots(log, tmp_path, ["com_zmp"])
    assert isinstance(error.value, ConfigError) and error.value.dataset == "/com"
    with pytest.raises(ConfigError, match=r"plot 'torques'.*'/control/tau'"):
        make_plots(log, tmp_path, ["torques"])


def test_unknown_kind_lists_the_kinds(standing_log, tmp_path):
    with pytest.raises(UnknownNameError, match="did you mean 'torques'") as error:
        make_plots(standing_log, tmp_path, ["torque"])
    assert error.value.valid == sorted(PLOTS)
    assert not list(tmp_path.iterdir())  # nothing drawn before the name was checked
