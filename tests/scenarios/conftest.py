"""Shared helpers of the experiment tests: bundled configs, runs through the ``wbc`` command."""

from __future__ import annotations

import functools
import json
import tempfile
from pathlib import Path

import yaml

from wbc.cli import bundled_configs, main

CONFIGS = bundled_configs()


@functools.lru_cache(maxsize=None)
def run_bundled(name: str, *options: str) -> tuple[int, dict, Path]:
    """Run bundled config ``name`` headless through ``wbc run`` once per session.

    Returns (exit code, metrics.json, output folder).
    """
    out = Path(tempfile.mkdtemp(prefix=f"wbc-{name}-"))
    code = main(["run", name, "--out", str(out), "--quiet", *options])
    return code, json.loads((out / "metrics.json").read_text()), out


def standing_document(**changes) -> dict:
    """The bundled standing experiment as a mapping, with top-level ``changes``."""
    document = yaml.safe_load(CONFIGS["standing"].read_text())
    document.update(changes)
    return document
