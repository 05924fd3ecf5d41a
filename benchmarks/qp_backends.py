"""Median solve time of every installed QP backend on random dense whole-body-sized QPs.

Each QP has n = 60 variables (default), p = 30 independent equalities (like the equation
of motion and contact constraints), bounds on every variable (some active) and the cost of
three 6-row tasks plus a weak posture task, built by :func:`wbc.solvers.build_qp`. The
same sequence of problems goes to every backend; it drifts slowly (as from one control
step to the next) so that the warm-started column measures what a controller sees.

Run from the repository root::

    OMP_NUM_THREADS=1 python benchmarks/qp_backends.py [--runs 300] [--n 60]

Times are wall-clock medians of :func:`wbc.solvers.solve_qp` (checks included) and of
the backend call alone, single-threaded.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")  # before any OpenMP runtime starts

import argparse  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

from wbc.solvers import (  # noqa: E402
    WARM_START_BACKENDS,
    Constraints,
    HierarchicalStrategy,
    Objective,
    SolverSettings,
    WeightedStrategy,
    available_backends,
    build_qp,
    solve_qp,
)


def problem_sequence(n: int, runs: int, seed: int) -> list:
    """``runs`` QPs drifting slowly from one random QP (equalities, bounds, four tasks)."""
    rng = np.random.default_rng(seed)
    p = n // 2
    A = rng.normal(size=(p, n))
    tasks = [rng.normal(size=(6, n)) for _ in range(3)]
    bound = rng.uniform(0.5, 2.0, n)
    b0, targets0 = rng.normal(size=p), [3.0 * rng.normal(size=6) for _ in tasks]
    posture_target = rng.normal(size=n)
    problems = []
    for k in range(runs):
        phase = 2.0 * np.pi * k / runs
        b = b0 * (1.0 + 0.05 * np.sin(phase))
        objectives = [Objective(E, f * (1.0 + 0.05 * np.cos(phase + i)))
                      for i, (E, f) in enumerate(zip(tasks, targets0))]
        objectives.append(Objective(np.eye(n), posture_target, weight=0.1, name="posture"))
        constraints = Constraints(n, A=A, b=b, lb=-bound, ub=bound)
        problems.append((objectives, constraints))
    return problems


def benchmark(backend: str, problems: list, warm: bool) -> dict[str, float]:
    settings = SolverSettings(backend, warm_start=warm)
    wall, inner, residuals, active = [], [], [], []
    failures = 0
    previous = None
    for objectives, constraints in problems:
        problem = build_qp(objectives, constraints)
        start = time.perf_counter()
        solution = solve_qp(problem, settings, initvals=previous if warm else None)
        wall.append(time.perf_counter() - start)
        inner.append(solution.solve_time)
        if not solution.success:
            failures += 1
            previous = None
            continue
        previous = solution.x
        residuals.append(solution.primal_residual)
        active.append(int(np.sum(np.isclose(np.abs(solution.x), constraints.ub, atol=1e-7))))
    return {"wall": float(np.median(wall)), "backend": float(np.median(inner)),
            "residual": max(residuals, default=np.inf), "failures": failures,
            "active": float(np.median(active)) if active else 0.0}


def strategy_times(backend: str, problems: list) -> tuple[float, float, int]:
    """Median wall-clock times [s] of both strategies on three levels, and their failures."""
    settings = SolverSettings(backend)
    weighted, hierarchical = WeightedStrategy(), HierarchicalStrategy()
    times: dict[str, list[float]] = {"weighted": [], "hierarchical": []}
    failures = 0
    for objectives, constraints in problems:
        levels = [objectives[:2], objectives[2:3], objectives[3:]]
        for name, strategy in (("weighted", weighted), ("hierarchical", hierarchical)):
            start = time.perf_counter()
            solution = strategy.solve(levels, constraints, settings)
            times[name].append(time.perf_counter() - start)
            failures += not solution.success
    return float(np.median(times["weighted"])), float(np.median(times["hierarchical"])), failures


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=300, help="QPs per backend (default 300)")
    parser.add_argument("--n", type=int, default=60, help="number of variables (default 60)")
    parser.add_argument("--seed", type=int, default=2012)
    args = parser.parse_args()
    problems = problem_sequence(args.n, args.runs, args.seed)
    start = time.perf_counter()
    for objectives, constraints in problems:
        build_qp(objectives, constraints)
    build = (time.perf_counter() - start) / len(problems)
    print(f"OMP_NUM_THREADS={os.environ['OMP_NUM_THREADS']}, n = {args.n}, "
          f"{args.n // 2} equalities, bounds on all variables, {args.runs} QPs per backend, "
          f"tolerance 1e-8; build_qp mean {build * 1e6:.0f} µs")
    print(f"{'backend':9s} {'cold [µs]':>10s} {'(backend)':>10s} {'warm [µs]':>10s} "
          f"{'failures':>8s} {'max residual':>12s} {'active bounds':>13s}")
    for backend in available_backends():
        cold = benchmark(backend, problems, warm=False)
        warm = benchmark(backend, problems, warm=True) if backend in WARM_START_BACKENDS else None
        warm_text = f"{warm['wall'] * 1e6:10.0f}" if warm else f"{'—':>10s}"
        print(f"{backend:9s} {cold['wall'] * 1e6:10.0f} {cold['backend'] * 1e6:10.0f} "
              f"{warm_text} {cold['failures']:8d} {cold['residual']:12.1e} "
              f"{cold['active']:13.0f}")
    print("\nStrategies (warm start on), levels [tasks 1-2], [task 3], [posture]:")
    print(f"{'backend':9s} {'weighted [µs]':>14s} {'hierarchical [µs]':>18s} {'failures':>8s}")
    for backend in available_backends():
        weighted, hierarchical, failures = strategy_times(backend, problems)
        print(f"{backend:9s} {weighted * 1e6:14.0f} {hierarchical * 1e6:18.0f} {failures:8d}")


if __name__ == "__main__":
    main()
