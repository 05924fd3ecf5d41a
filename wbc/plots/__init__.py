"""PNG plots of a run log, in the manner of the thesis's figures (chapter 3)."""

from wbc.plots.run_log import RunLog
from wbc.plots.style import DPI, FIGURE_SIZE

__all__ = ["DPI", "FIGURE_SIZE", "RunLog"]
