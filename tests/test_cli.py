"""The ``wbc`` command."""

from __future__ import annotations

import subprocess
import sys

from wbc import __version__
from wbc.cli import main


def test_version_is_printed():
    result = subprocess.run(
        [sys.executable, "-m", "wbc.cli", "--version"], capture_output=True, text=True, check=True
    )
    assert result.stdout.strip() == f"wbc {__version__}"


def test_info_prints_the_icub_summary(capsys):
    assert main(["info"]) == 0
    out = capsys.readouterr().out
    assert "nq = 39, nv = 38, actuated = 32" in out
    assert "l_knee" in out and "lf4" in out


def test_info_on_a_missing_file_fails_with_a_message(capsys, tmp_path):
    assert main(["info", str(tmp_path / "nope.urdf")]) == 2
    assert "URDF file not found" in capsys.readouterr().err


def test_list_shows_every_bundled_config_with_its_description(capsys):
    from wbc.cli import bundled_configs
    from wbc.config import load_config

    assert main(["list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    configs = bundled_configs()
    assert len(lines) == len(configs) >= 8
    for line, (name, path) in zip(lines, configs.items()):
        assert line.split()[0] == name
        assert load_config(path).description in line


def test_check_validates_without_running(capsys, tmp_path):
    assert main(["check", "standing", "walking"]) == 0
    assert capsys.readouterr().out.count("ok: ") == 2
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nduration: 1.0\ntasks:\n  - {name: p, type: joint, kp: ten}\n")
    assert main(["check", str(bad)]) == 2
    err = capsys.readouterr().err
    assert f"{bad}: tasks[0].kp: Input should be a valid number" in err
    assert not (tmp_path / "runs").exists()


def test_run_of_an_unknown_config_fails_before_running(capsys, tmp_path):
    assert main(["run", "no_such_experiment", "--out", str(tmp_path / "out")]) == 2
    assert "no experiment file 'no_such_experiment'" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_run_writes_log_metrics_and_plots_and_reports_a_failed_bound(capsys, tmp_path):
    import json

    out = tmp_path / "standing"
    code = main(["run", "standing", "--duration", "0.2", "--out", str(out),
                 "--set", "expect.weight_error={max: 1.0e-12}"])
    assert code == 1  # the impossible bound fails, the run itself is complete
    text = capsys.readouterr().out
    assert "FAIL weight_error" in text and "FAILED" in text
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["steps"] == 20 and metrics["passed"] is False
    assert metrics["expect"]["weight_error"]["passed"] is False
    assert (out / "log.h5").is_file()
    plots = sorted(p.name for p in (out / "plots").glob("*.png"))
    assert plots and all((out / "plots" / p).stat().st_size > 1000 for p in plots)
