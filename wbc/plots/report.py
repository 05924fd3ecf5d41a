"""Every plot of a run log at once: ``make_plots(log, out_dir, kinds)``.

The experiment runner calls it after a run (``DIR/plots/<kind>.png``); it can be called on
any log, also one of an older version: without ``kinds`` it draws every kind whose data
the log has and leaves out the others.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path

from wbc.exceptions import MissingDataError, UnknownNameError
from wbc.plots.board import plot_board
from wbc.plots.com_zmp import plot_com_zmp
from wbc.plots.contact_forces import plot_contact_forces
from wbc.plots.decision import plot_decision
from wbc.plots.distances import plot_distances
from wbc.plots.run_log import RunLog
from wbc.plots.torques import plot_torques
from wbc.plots.weights import plot_weights

#: {kind: plot function (log, path) -> path}, in the order :func:`make_plots` draws them.
PLOTS: dict[str, Callable[[RunLog, Path], Path]] = {
    "torques": plot_torques,
    "weights": plot_weights,
    "com_zmp": plot_com_zmp,
    "contact_forces": plot_contact_forces,
    "distances": plot_distances,
    "board": plot_board,
    "decision": plot_decision,
}


def make_plots(log: str | Path, out_dir: Path, kinds: Sequence[str] | None = None) -> list[Path]:
    """Write ``out_dir/<kind>.png`` for each kind; returns the files written.

    Args:
        log: the run log (``log.h5``).
        out_dir: folder of the PNG files (created if needed).
        kinds: keys of :data:`PLOTS` (or one key); None: every kind whose data the log has.

    Raises:
        UnknownNameError: a kind that is not in :data:`PLOTS`.
        MissingDataError: (a :class:`~wbc.exceptions.ConfigError`) a kind asked for whose
            data the log lacks; the message names the kind and the dataset.
    """
    if isinstance(kinds, str):
        kinds = [kinds]
    for kind in kinds or ():
        if kind not in PLOTS:
            raise UnknownNameError("plot kind", kind, PLOTS)
    chosen = list(PLOTS) if kinds is None else list(dict.fromkeys(kinds))
    out_dir = Path(out_dir)
    written = []
    with RunLog(log) as run_log:
        for kind in chosen:
            try:
                written.append(PLOTS[kind](run_log, out_dir / f"{kind}.png"))
            except MissingDataError as missing:
                if kinds is None:
                    continue
                raise MissingDataError(f"plot {kind!r}: {missing}", missing.dataset) from missing
    return written
