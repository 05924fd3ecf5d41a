"""Solving the test set with every backend and scoring the answers as qpbenchmark does.

Settings (qpbenchmark's names):

- ``default``: each backend's own defaults, ``qpsolvers.solve_problem(problem, backend)``
  with no option;
- ``high_accuracy`` (ε = 1e-9) and ``low_accuracy`` (ε = 1e-3): ε mapped onto each
  backend's options as the controller does, ``SolverSettings(backend, ε).backend_options``,
  and the backend called as the controller calls it (wbc's adapter when it has one:
  cvxopt's LDLᵀ solver, proxqp's closest-feasible retry).

Every backend starts cold (no initial guess). A backend *finds* a solution when it
returns a finite x with the multipliers its residuals need. It *succeeds* when it finds
one within the time limit whose primal residual, dual residual and duality gap, computed
from x, y, z, z_box by ``qpsolvers.Solution`` for every backend alike, are all below the
setting's tolerance: 1 for ``default`` (qpbenchmark's default tolerances, primal = dual =
gap = 1, ``qpbenchmark/test_set.py``, ``TestSet.define_tolerances``), ε otherwise.

Aggregates, per setting and backend, over all problems:

- success rate [%];
- shifted geometric means (shift 10, as qpbenchmark) of the runtime [s] and of each
  residual, divided by the best backend's. A failed solve counts at the time limit
  (:data:`TIME_LIMIT`) in the runtime mean; a solve that found nothing counts at the
  setting's tolerance in the residual means (qpbenchmark's rule), a solve that found an
  inaccurate point with its own residuals, floored at the problem's rounding level
  (:func:`rounding_level`);
- median and 99th percentile of the runtime [µs] of the solves that found a point, and
  the medians of their residuals.

Runtime: the wall-clock time of the backend call (qpsolvers' conversions included, as in
qpbenchmark), the median of ``repeats`` solves made in interleaved rounds (every problem
and backend once per round) so that a slow spell of the shared machine spreads over all.
"""

from __future__ import annotations

import math
import os
import sys
import time
import warnings
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np
import qpsolvers

SETTINGS: tuple[str, ...] = ("default", "high_accuracy", "low_accuracy")
#: Validation tolerance of each setting (primal residual, dual residual, duality gap).
TOLERANCES: Mapping[str, float] = {"default": 1.0, "high_accuracy": 1e-9, "low_accuracy": 1e-3}
#: ε given to the backends in each setting (None: their own defaults).
BACKEND_TOLERANCES: Mapping[str, float | None] = {
    "default": None, "high_accuracy": 1e-9, "low_accuracy": 1e-3}
TIME_LIMIT = 0.1
"""Runtime [s] a failed solve counts for, and beyond which a solve fails: ten control
periods of dt = 0.01 s (qpbenchmark's own limits, 10 s and more, are for far larger QPs)."""
SHIFT = 10.0
"""Shift of the shifted geometric means (qpbenchmark's)."""
MACHINE_EPSILON = float(np.finfo(float).eps)


def rounding_level(problem: qpsolvers.Problem) -> float:
    """ε_mach · max(1, ‖q‖∞, ‖h‖∞, ‖b‖∞, finite |lb|, |ub|): the residual that rounding of
    the problem's data alone makes. Residuals below it count as it in the means: two exact
    answers then tie, instead of an exact zero (a strictly feasible interior point) making
    every other backend's ratio infinite."""
    magnitude = 1.0
    for vector in (problem.q, problem.h, problem.b, problem.lb, problem.ub):
        if vector is not None:
            finite = np.abs(np.asarray(vector, dtype=float))
            finite = finite[np.isfinite(finite)]
            magnitude = max(magnitude, float(finite.max(initial=0.0)))
    return MACHINE_EPSILON * magnitude


@dataclass(frozen=True)
class Outcome:
    """One backend on one problem in one setting.

    Attributes:
        found: a finite x (and the multipliers its residuals need) was returned.
        runtime: median wall-clock time of the backend call [s].
        primal, dual, gap: residuals of the returned point (inf when nothing was found).
        status: what went wrong, or "found".
    """

    found: bool
    runtime: float
    primal: float
    dual: float
    gap: float
    status: str = "found"


def is_success(outcome: Outcome, tolerance: float, time_limit: float = TIME_LIMIT) -> bool:
    """Found within ``time_limit`` [s], with each residual below ``tolerance``."""
    return (outcome.found and outcome.runtime <= time_limit and outcome.primal < tolerance
            and outcome.dual < tolerance and outcome.gap < tolerance)


def shifted_geometric_mean(values: Iterable[float], shift: float = SHIFT) -> float:
    """(Π (v_i + s))^(1/N) − s of non-negative values, computed as s · expm1(mean log1p(v/s))
    so that values far below the shift (residuals ≈ 1e-12 with s = 10) keep their digits."""
    array = np.asarray(list(values), dtype=float)
    if array.size == 0:
        raise ValueError("shifted geometric mean of no value")
    if shift < 1.0:
        raise ValueError(f"shift must be at least 1, got {shift}")
    if np.any(array < 0.0) or np.any(np.isnan(array)):
        raise ValueError(f"shifted geometric mean needs non-negative values, got {array.min()}")
    return float(shift * np.expm1(np.mean(np.log1p(array / shift))))


def backend_call(backend: str, setting: str) -> Callable[[qpsolvers.Problem], qpsolvers.Solution]:
    """The call that solves a problem with ``backend`` in ``setting`` (module docstring)."""
    if setting not in SETTINGS:
        raise ValueError(f"setting must be one of {SETTINGS}, got {setting!r}")
    epsilon = BACKEND_TOLERANCES[setting]
    if epsilon is None:
        return lambda problem: qpsolvers.solve_problem(problem, backend)
    from wbc.solvers import BACKENDS, SolverSettings

    options = dict(SolverSettings(backend, tolerance=epsilon).backend_options)
    adapter = BACKENDS[backend].adapter
    if adapter is not None:
        return lambda problem: adapter(problem, initvals=None, **options)
    return lambda problem: qpsolvers.solve_problem(problem, backend, **options)


@contextmanager
def quiet_stdout() -> Iterator[None]:
    """Silence what backends print from C on file descriptor 1 (osqp's polishing notes)."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "w") as devnull:
            os.dup2(devnull.fileno(), 1)
            yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)


def timed_solve(call: Callable,
                problem: qpsolvers.Problem) -> tuple[qpsolvers.Solution | None, float, str]:
    """(solution or None, wall-clock time [s], error text) of one call; never raises."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        start = time.perf_counter()
        try:
            solution = call(problem)
        except Exception as exc:  # a backend's failure is a result, not a crash
            return None, time.perf_counter() - start, f"{type(exc).__name__}: {exc}"[:200]
        return solution, time.perf_counter() - start, ""


def score(problem: qpsolvers.Problem, solution: qpsolvers.Solution | None, runtime: float,
          error: str = "") -> Outcome:
    """The :class:`Outcome` of ``solution`` (residuals by qpsolvers, the same for all)."""
    if solution is None:
        return Outcome(False, runtime, math.inf, math.inf, math.inf, error or "raised")
    x = None if solution.x is None else np.asarray(solution.x, dtype=float)
    if not solution.found or x is None or x.shape != (problem.q.size,) or not np.isfinite(x).all():
        return Outcome(False, runtime, math.inf, math.inf, math.inf, "no solution found")
    checked = qpsolvers.Solution(problem)
    checked.found, checked.x = True, x
    for name in ("y", "z", "z_box"):
        value = getattr(solution, name)
        setattr(checked, name, None if value is None else np.asarray(value, dtype=float))
    residuals = (checked.primal_residual(), checked.dual_residual(), checked.duality_gap())
    if not all(np.isfinite(residuals)):
        return Outcome(False, runtime, math.inf, math.inf, math.inf, "multipliers missing")
    return Outcome(True, runtime, *map(float, residuals))


@dataclass(frozen=True)
class Evaluation:
    """Outcomes of every (setting, backend) on every problem, in test-set order."""

    problems: tuple[str, ...]
    outcomes: Mapping[tuple[str, str], tuple[Outcome, ...]]
    repeats: int
    rounding_levels: tuple[float, ...]

    @property
    def settings(self) -> list[str]:
        return list(dict.fromkeys(s for s, _ in self.outcomes))

    @property
    def backends(self) -> list[str]:
        return list(dict.fromkeys(b for _, b in self.outcomes))


def evaluate(problems: Sequence, backends: Sequence[str], settings: Sequence[str] = SETTINGS,
             repeats: int = 7, progress: Callable[[str], None] | None = None) -> Evaluation:
    """Solve each of ``problems`` (``RecordedQP``) with each backend in each setting."""
    if repeats < 1:
        raise ValueError(f"repeats must be at least 1, got {repeats}")
    calls = {(s, b): backend_call(b, s) for s in settings for b in backends}
    results: dict[tuple[str, str], list] = {key: [None] * len(problems) for key in calls}
    times: dict[tuple[str, str], list[list[float]]] = {
        key: [[] for _ in problems] for key in calls}
    for round_index in range(repeats):
        with quiet_stdout():
            for i, record in enumerate(problems):
                for key, call in calls.items():
                    solution, runtime, error = timed_solve(call, record.problem)
                    times[key][i].append(runtime)
                    if round_index == 0:
                        results[key][i] = (solution, error)
        if progress is not None:
            progress(f"round {round_index + 1}/{repeats}")
    outcomes = {}
    for key in calls:
        outcomes[key] = tuple(
            score(record.problem, results[key][i][0], float(np.median(times[key][i])),
                  results[key][i][1])
            for i, record in enumerate(problems))
    return Evaluation(tuple(r.name for r in problems), outcomes, repeats,
                      tuple(rounding_level(r.problem) for r in problems))


@dataclass(frozen=True)
class Summary:
    """The figures of one backend in one setting (module docstring)."""

    success_rate: float
    runtime_shm: float
    primal_shm: float
    dual_shm: float
    gap_shm: float
    runtime_median_us: float
    runtime_p99_us: float
    primal_median: float
    dual_median: float
    gap_median: float
    found: int
    succeeded: int
    count: int


def _means(outcomes: Sequence[Outcome], tolerance: float, time_limit: float,
           floors: Sequence[float]) -> dict[str, float]:
    success = [is_success(o, tolerance, time_limit) for o in outcomes]

    def residuals(name: str) -> list[float]:
        return [max(getattr(o, name), floor) if o.found else tolerance
                for o, floor in zip(outcomes, floors)]

    return {
        "runtime": shifted_geometric_mean(
            [o.runtime if ok else time_limit for o, ok in zip(outcomes, success)]),
        "primal": shifted_geometric_mean(residuals("primal")),
        "dual": shifted_geometric_mean(residuals("dual")),
        "gap": shifted_geometric_mean(residuals("gap")),
    }


def summarize(evaluation: Evaluation, setting: str,
              time_limit: float = TIME_LIMIT) -> dict[str, Summary]:
    """{backend: Summary} for ``setting``, the means divided by the best backend's."""
    tolerance = TOLERANCES[setting]
    backends = [b for s, b in evaluation.outcomes if s == setting]
    means = {b: _means(evaluation.outcomes[setting, b], tolerance, time_limit,
                       evaluation.rounding_levels) for b in backends}
    best = {metric: min(m[metric] for m in means.values()) for metric in next(iter(means.values()))}

    table = {}
    for backend in backends:
        outcomes = evaluation.outcomes[setting, backend]
        found = [o for o in outcomes if o.found]
        succeeded = sum(is_success(o, tolerance, time_limit) for o in outcomes)
        runtimes = np.array([o.runtime for o in found]) * 1e6
        table[backend] = Summary(
            success_rate=100.0 * succeeded / len(outcomes),
            runtime_shm=means[backend]["runtime"] / best["runtime"],
            primal_shm=means[backend]["primal"] / best["primal"],
            dual_shm=means[backend]["dual"] / best["dual"],
            gap_shm=means[backend]["gap"] / best["gap"],
            runtime_median_us=float(np.median(runtimes)) if found else math.nan,
            runtime_p99_us=float(np.percentile(runtimes, 99)) if found else math.nan,
            primal_median=float(np.median([o.primal for o in found])) if found else math.nan,
            dual_median=float(np.median([o.dual for o in found])) if found else math.nan,
            gap_median=float(np.median([o.gap for o in found])) if found else math.nan,
            found=len(found), succeeded=succeeded, count=len(outcomes))
    return table
