"""What the chapter-3 benchmark scripts share: their command line, the bundled configs
they run, and their results (a JSON file and a figure of one name)."""

from __future__ import annotations

import argparse
import json
from collections.abc import Callable, Sequence
from pathlib import Path

from wbc.model.resources import data_dir

RESULTS = Path(__file__).parent / "results"


def command_line(description: str, experiments: Sequence[str]) -> argparse.Namespace:
    """--duration (simulated time per run), --experiments (bundled config names), --out."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--duration", type=float,
                        help="simulated time per run [s] (default: the config's)")
    parser.add_argument("--experiments", nargs="+", default=list(experiments))
    parser.add_argument("--out", type=Path, default=RESULTS)
    return parser.parse_args()


def bundled(names: Sequence[str]) -> list[str]:
    """The ``names`` that are bundled configs, in order; the others are reported skipped."""
    available = {path.stem for path in data_dir("configs").glob("*.yaml")}
    for name in names:
        if name not in available:
            print(f"{name}: no bundled config, skipped")
    return [name for name in names if name in available]


def write_results(folder: Path, stem: str, data: object, draw: Callable[[Path], object]) -> None:
    """``folder/stem.json`` holding ``data``, and ``folder/stem.png`` drawn by ``draw``."""
    folder.mkdir(parents=True, exist_ok=True)
    table, figure = folder / f"{stem}.json", folder / f"{stem}.png"
    table.write_text(json.dumps(data, indent=2) + "\n")
    draw(figure)
    print(f"written {table} and {figure}")
