"""``wbc view``: arguments, the run folder or log it opens, errors as messages."""

from __future__ import annotations

import pytest

from wbc.cli import build_parser, main
from wbc.exceptions import ConfigError
from wbc.viz.command import log_path, view


def test_view_subcommand_parses_its_options():
    args = build_parser().parse_args(["view", "runs/walking", "--port", "9001", "--speed", "2.5",
                                      "--no-browser-hint"])
    assert args.handler is view
    options = (args.log, args.port, args.speed, args.no_browser_hint)
    assert options == ("runs/walking", 9001, 2.5, True)
    defaults = build_parser().parse_args(["view", "log.h5"])
    assert (defaults.port, defaults.speed, defaults.no_browser_hint) == (8080, 1.0, False)


def test_a_run_folder_opens_its_log(standing_run, standing_log):
    assert log_path(standing_run) == standing_log
    assert log_path(standing_log) == standing_log


def test_missing_logs_and_bad_speeds_are_messages(tmp_path, capsys):
    with pytest.raises(ConfigError, match="no run log"):
        log_path(tmp_path)  # a folder without log.h5
    assert main(["view", str(tmp_path / "nowhere")]) == 2
    assert "no run log" in capsys.readouterr().err
    assert main(["view", str(tmp_path), "--speed", "0"]) == 2
    assert "replay speed must be in (0, 100]" in capsys.readouterr().err
