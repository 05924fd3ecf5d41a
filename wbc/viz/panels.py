"""Information panels of the GUI: task weights and action interests as bars, metrics, events."""

from __future__ import annotations

import html
import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import viser

from wbc.exceptions import ConfigError
from wbc.viz.log_source import LogSource, decode_json_attr


def bars_html(labels: Sequence[str], values: np.ndarray, scale: float, unit: str = "") -> str:
    """A table of horizontal bars, ``values / scale`` of the full width, with the values."""
    rows = []
    for label, value in zip(labels, values):
        fraction = 0.0
        if np.isfinite(value) and scale > 0.0:
            fraction = min(max(value / scale, 0.0), 1.0)
        rows.append(
            f"<tr><td style='padding-right:6px;white-space:nowrap'>{html.escape(label)}</td>"
            f"<td style='width:100%'><div style='background:#dde3ea;height:10px;border-radius:3px'>"
            f"<div style='background:#2f7de1;height:10px;border-radius:3px;"
            f"width:{100 * fraction:.1f}%'>"
            f"</div></div></td><td style='padding-left:6px;text-align:right;font-family:monospace'>"
            f"{value:.3g}{unit}</td></tr>"
        )
    table = "<table style='width:100%;font-size:0.8em;border-collapse:collapse'>"
    return table + "".join(rows) + "</table>"


class BarsPanel:
    """Bars of one scalar series per name (``<group>/<name>/<quantity>``), for a row.

    The bar scale is the largest value met so far (at least ``floor``), so that bars keep
    their meaning from one row to the next.
    """

    def __init__(
        self, server: viser.ViserServer, source: LogSource, group: str, quantity: str, floor: float
    ) -> None:
        self.names = tuple(
            name for name in source.children(group) if f"{group}/{name}/{quantity}" in source.series
        )
        self._series = [source.series[f"{group}/{name}/{quantity}"] for name in self.names]
        self._scale = floor
        self.html = server.gui.add_html("") if self.names else None
        self._shown = ""

    def show(self, row: int) -> None:
        if self.html is None:
            return
        values = np.array([float(values[row]) for values in self._series])
        finite = values[np.isfinite(values)]
        if finite.size:
            self._scale = max(self._scale, float(finite.max()))
        content = bars_html(self.names, values, self._scale)
        if content != self._shown:  # weights rarely change: send only what changed
            self.html.content = self._shown = content


def read_metrics(log_path: Path) -> dict[str, Any] | None:
    """``metrics.json`` next to ``log_path``, or None if there is none."""
    path = log_path.parent / "metrics.json"
    if not path.is_file():
        return None
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise ConfigError(f"{path} is not valid JSON: {exc}") from exc


def flatten_metrics(metrics: Mapping[str, Any], prefix: str = "") -> list[tuple[str, str]]:
    """(dotted name, formatted value) of every leaf of a nested metrics mapping."""
    items: list[tuple[str, str]] = []
    for key, value in metrics.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            items.extend(flatten_metrics(value, f"{name}."))
        elif isinstance(value, bool) or not isinstance(value, (int, float)):
            items.append((name, str(value)))
        else:
            items.append((name, f"{value:.4g}"))
    return items


def metrics_markdown(metrics: Mapping[str, Any] | None) -> str:
    if metrics is None:
        return "No `metrics.json` next to this log."
    rows = "\n".join(f"| {name} | {value} |" for name, value in flatten_metrics(metrics))
    return "| metric | value |\n| --- | --- |\n" + rows


def events_markdown(source: LogSource) -> str:
    """The run's events (attrs ``log`` of ``/events``) as a list, or a note that there are none."""
    events = decode_json_attr(source.group_attrs.get("events", {}), "log", None)
    if events is None:
        return "No `/events` in this log."
    if not events:
        return "No event fired."
    return "\n".join(f"- {float(e['t']):.2f} s: **{e['event']}**" for e in events)


class InfoPanels:
    """Task weights, decision interests, metrics and events, in GUI folders."""

    def __init__(
        self, server: viser.ViserServer, source: LogSource, metrics: Mapping | None
    ) -> None:
        with server.gui.add_folder("Task weights"):
            self.weights = BarsPanel(server, source, "control/tasks", "weight", floor=1e-12)
            if not self.weights.names:
                server.gui.add_markdown("No `/control/tasks` in this log.")
        self.interests: BarsPanel | None = None
        if source.has("decision"):
            with server.gui.add_folder("Decision: interests"):
                self.interests = BarsPanel(server, source, "decision", "interest", floor=1.0)
        with server.gui.add_folder("Metrics", expand_by_default=False):
            server.gui.add_markdown(metrics_markdown(metrics))
        with server.gui.add_folder("Events", expand_by_default=False):
            server.gui.add_markdown(events_markdown(source))

    def show(self, row: int) -> None:
        self.weights.show(row)
        if self.interests is not None:
            self.interests.show(row)
