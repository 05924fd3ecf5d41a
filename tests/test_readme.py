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


def test_readme_commands_name_real_configs_and_options():
    from wbc.cli import build_parser, bundled_configs

    text = README.read_text()
    commands = re.findall(r"^(?:.*&& )?(wbc [^\n#]*?)\s*(?:#.*)?$", text, re.M)
    assert "wbc run walking" in commands
    parser = build_parser()
    configs = bundled_configs()
    for command in commands:
        args = parser.parse_args(command.split()[1:])  # exits on an unknown option
        if args.command == "run":
            assert args.config in configs or Path(args.config).is_file(), command
