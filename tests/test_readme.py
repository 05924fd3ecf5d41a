"""The README's Python example runs and does what it says."""

from __future__ import annotations

import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_example_keeps_the_icub_standing(capsys):
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), re.S)
    assert blocks, "README has no python example"
    namespace: dict = {}
    exec(compile(blocks[0], "README.md", "exec"), namespace)
    moved = float(re.search(r"pelvis moved ([0-9.]+) mm", capsys.readouterr().out).group(1))
    assert moved < 5.0  # the standing criterion: pelvis within 5 mm
