"""Information panels: weight bars, metrics table, events list."""

from __future__ import annotations

import json
import re

import numpy as np

from wbc.viz import Hdf5LogSource
from wbc.viz.panels import (
    bars_html,
    events_markdown,
    flatten_metrics,
    metrics_markdown,
    read_metrics,
)


def bar_widths(html: str) -> list[float]:
    return [float(w) for w in re.findall(r"#2f7de1[^']*width:([0-9.]+)%", html)]


def test_bars_are_the_values_over_the_scale_clipped_to_the_width():
    values = np.array([1.0, 0.25, 3.0, np.nan])
    html = bars_html(["posture", "com", "hand", "off"], values, scale=2.0)
    assert bar_widths(html) == [50.0, 12.5, 100.0, 0.0]
    assert "posture" in html and "0.25" in html and "nan" in html
    assert bar_widths(bars_html(["<b>"], np.array([1.0]), 0.0)) == [0.0]
    assert "&lt;b&gt;" in bars_html(["<b>"], np.array([1.0]), 1.0)  # names are escaped


def test_metrics_of_the_run_are_read_and_listed(standing_run, standing_log):
    metrics = read_metrics(standing_log)
    assert metrics == json.loads((standing_run / "metrics.json").read_text())
    names = dict(flatten_metrics(metrics))
    assert names["steps"] == "30" and names["experiment"] == "standing"
    assert "expect.pelvis_displacement.max" in names
    table = metrics_markdown(metrics)
    assert table.startswith("| metric | value |") and "| qp_failures | 0 |" in table
    assert metrics_markdown(None) == "No `metrics.json` next to this log."
    assert read_metrics(standing_run / "elsewhere" / "log.h5") is None


def test_events_are_listed_or_said_absent(standing_log, edited_log):
    assert events_markdown(Hdf5LogSource(standing_log)) == "No event fired."

    def fire(file):
        events = [{"t": 1.5, "event": "walk", "actions": ["walk to (-0.5, 0)"]}]
        file["events"].attrs["log"] = json.dumps(events)

    assert events_markdown(Hdf5LogSource(edited_log(fire))) == "- 1.50 s: **walk**"

    def remove(file):
        del file["events"]

    assert events_markdown(Hdf5LogSource(edited_log(remove))) == "No `/events` in this log."
