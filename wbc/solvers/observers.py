"""Watching the QPs a controller solves: for benchmarks that record real test sets.

Inside ``with observe_qps(callback):`` every QP given to a backend (each QP of a
strategy, every level of a hierarchical cascade) is passed to ``callback(problem,
settings)`` just before it is solved. The caller may reuse the problem's arrays after
the call: a callback that keeps them must copy them. Outside such a block nothing is
called and nothing is paid.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING

import qpsolvers

if TYPE_CHECKING:
    from wbc.solvers.settings import SolverSettings

QPObserver = Callable[[qpsolvers.Problem, "SolverSettings"], None]

#: The active observers (a tuple, replaced on change, read without a lock).
ACTIVE: tuple[QPObserver, ...] = ()


@contextmanager
def observe_qps(callback: QPObserver) -> Iterator[None]:
    """Call ``callback(problem, settings)`` for every QP solved inside the block."""
    global ACTIVE
    ACTIVE = (*ACTIVE, callback)
    try:
        yield
    finally:
        ACTIVE = tuple(c for c in ACTIVE if c is not callback)


def notify(problem: qpsolvers.Problem, settings: SolverSettings) -> None:
    for callback in ACTIVE:
        callback(problem, settings)
