"""Errors raised by wbc: one base class, specific subclasses with actionable messages."""

from __future__ import annotations

import difflib
from collections.abc import Iterable


class WbcError(Exception):
    """Base class of every error raised by wbc."""


class ResourceNotFound(WbcError, FileNotFoundError):
    """A robot description, mesh folder or bundled file is missing."""


class UnknownNameError(WbcError, KeyError):
    """A joint, frame, body, task or object name that does not exist."""

    def __init__(self, kind: str, name: str, valid: Iterable[str]) -> None:
        valid = sorted(valid)
        close = difflib.get_close_matches(name, valid, n=3)
        hint = f"; did you mean {', '.join(map(repr, close))}?" if close else ""
        listing = ", ".join(valid) if len(valid) <= 40 else ", ".join(valid[:40]) + ", ..."
        message = f"unknown {kind} {name!r}{hint} (valid {kind}s: {listing})"
        super().__init__(message)
        self.kind, self.name, self.valid = kind, name, valid
        self.message = message

    def __str__(self) -> str:  # KeyError would quote the message
        return self.message


class DimensionError(WbcError, ValueError):
    """An array whose shape is not the one expected."""


class NonFiniteError(WbcError, ValueError):
    """An input containing NaN or infinity."""


class ConfigError(WbcError, ValueError):
    """An invalid experiment configuration."""


class MissingDataError(ConfigError):
    """A dataset a reader needs is absent from a log (e.g. a plot of a quantity not recorded)."""

    def __init__(self, message: str, dataset: str) -> None:
        super().__init__(message)
        self.dataset = dataset


class UnsupportedPairError(ConfigError):
    """Two shapes for which no distance (collision) function exists."""


class QPError(WbcError):
    """A quadratic program that cannot be set up as asked (settings, backend, options).

    A QP that is well formed but has no solution is not an error: the solvers report
    it in ``Solution.success`` and ``Solution.status``.
    """


class UnknownBackendError(QPError, UnknownNameError):
    """A QP backend that is not supported by wbc or not installed."""


class SimulationDiverged(WbcError, ArithmeticError):
    """A simulated state became non-finite or absurd: the integration cannot go on."""


class NoSupportError(WbcError, ValueError):
    """Contact forces that do not push on the floor: the ZMP does not exist."""
