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
