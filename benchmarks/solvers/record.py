"""Record the solver test set: the QPs the LQP controller hands to its backend in closed loop.

Each bundled experiment (standing, swinging, walking, and the stand-up and grab ones when
their configs exist) runs with the reference backend (daqp, the config's tolerance) in
both formalisms (full X = [q̈ w τ], action χ = [w τ]) and both strategies (weighted,
Algorithm 6; hierarchical, Algorithm 5). Inside ``wbc.solvers.observe_qps`` every
QP given to the backend is copied: the stage 1 and stage 2 of each two-stage
least-squares solve, for every level of a cascade. For the hierarchical runs, a config
whose tasks are all at level 0 gets its joint-space tasks (posture, spine: ``joint`` and
``torque`` tasks) one level below the others, when it has others (or walks); with only
joint tasks it keeps one level.

Steps are sampled evenly among those that called a backend, with an equal share of the
budget for each run that produced QPs (a run with fewer gives all it has), and every QP of
a sampled step is kept. Each kept QP is solved again with daqp and the options the
controller gave it; that solution (x and its multipliers) is stored as the reference.
Where daqp found none (it failed in the loop as well: the same call), the reference is
that of quadprog, clarabel or piqp (the first whose point meets the constraints as the
controller requires); a QP none of them solves is left out and counted. The same code
and configs give the same problems.

Run from the repository root::

    OMP_NUM_THREADS=1 python benchmarks/solvers/record.py [--configs walking ...] [--budget 100]
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")  # before Pinocchio's OpenMP runtime starts

import argparse  # noqa: E402
import datetime  # noqa: E402
import sys  # noqa: E402
import warnings  # noqa: E402
from collections.abc import Mapping, Sequence  # noqa: E402
from dataclasses import dataclass  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import qpsolvers  # noqa: E402
import yaml  # noqa: E402

from qp_set import RecordedQP, write_test_set  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
DEFAULT_OUTPUT = ROOT / "benchmarks" / "data" / "wbc_qps_v1.h5"
REFERENCE_BACKEND = "daqp"
#: Backends tried, in order, for the reference solution of a QP the reference backend did
#: not solve: a dual active-set method exact up to rounding, then two interior-point ones.
FALLBACK_BACKENDS = ("quadprog", "clarabel", "piqp")
FORMALISMS = ("full", "action")
STRATEGIES = ("weighted", "hierarchical")
#: Tasks of the joint space, put below the others in a hierarchy built by :func:`hierarchy`.
LOWER_TASK_TYPES = ("joint", "torque")
DEFAULT_BUDGET = 100


def default_configs(config_dir: Path = ROOT / "configs") -> list[Path]:
    """standing, swinging, walking, then standup and grab (or the first grab*) if present."""
    paths = [config_dir / f"{name}.yaml" for name in ("standing", "swinging", "walking")]
    for family in ("standup", "grab"):
        exact = config_dir / f"{family}.yaml"
        variants = sorted(config_dir.glob(f"{family}*.yaml"))
        if exact.is_file():
            paths.append(exact)
        elif variants:
            paths.append(variants[0])
    return [path for path in paths if path.is_file()]


def hierarchy(document: Mapping) -> list[dict] | None:
    """The config's tasks with joint-space tasks one level down, or None to keep them.

    None when the config already uses several levels, has no joint-space task, or has
    nothing else to put above them (no other task and no walking).
    """
    tasks = [dict(task) for task in document.get("tasks", [])]
    if len({task.get("level", 0) for task in tasks}) > 1:
        return None
    lower = [task for task in tasks if task.get("type") in LOWER_TASK_TYPES]
    others = len(tasks) - len(lower) + (document.get("walking") is not None)
    if not lower or others == 0:
        return None
    for task in lower:
        task["level"] = 1
    return tasks


@dataclass
class ObservedQP:
    """A copy of one QP given to the backend during a run, with its labels."""

    problem: qpsolvers.Problem
    options: dict
    tolerance: float
    step: int = -1
    time: float = 0.0
    level: int = -1
    stage: int = -1


def _copy(problem: qpsolvers.Problem) -> qpsolvers.Problem:
    arrays = {name: None if getattr(problem, name) is None
              else np.array(getattr(problem, name), dtype=float, copy=True)
              for name in ("P", "q", "G", "h", "A", "b", "lb", "ub")}
    return qpsolvers.Problem(**arrays)


def backend_calls(levels) -> list[tuple[int, int]]:
    """(level, stage) of each backend call of one strategy solve, from its level reports
    (``LevelStatistics.stages``: none for a level whose unconstrained optimum met every
    row or that the levels above determined; stage 1, then stage 2 when the flat
    directions were refined; both attempts of a level solved again)."""
    return [(statistics.level, stage) for statistics in levels for stage in statistics.stages]


def run_and_observe(path: Path, formalism: str, strategy: str) -> tuple[list[ObservedQP], dict]:
    """Every QP the reference backend receives in one run of ``path``, labelled."""
    from wbc.scenarios import Experiment
    from wbc.solvers import observe_qps

    document = yaml.safe_load(path.read_text())
    overrides: dict = {"controller.backend": REFERENCE_BACKEND,
                       "controller.formalism": formalism, "controller.strategy": strategy}
    tasks = hierarchy(document) if strategy == "hierarchical" else None
    if tasks is not None:
        overrides["tasks"] = tasks
    experiment = Experiment.from_file(path, overrides)
    world, config = experiment.world, experiment.config
    observed: list[ObservedQP] = []

    def keep(problem: qpsolvers.Problem, settings) -> None:
        observed.append(ObservedQP(_copy(problem), dict(settings.backend_options),
                                   settings.tolerance))

    steps = int(round(config.duration / config.dt))
    levels = 0
    experiment.measurements.update()
    with observe_qps(keep), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # failed QPs: counted in the summary
        for step in range(steps):
            start, t = len(observed), world.t
            experiment.events.update(t)
            world.step(config.dt)
            experiment.measurements.update()
            reports = experiment.controller.solution.qp.levels
            levels = max(levels, len(reports))
            calls = backend_calls(reports)
            new = observed[start:]
            if len(calls) != len(new):
                raise RuntimeError(
                    f"{path.stem} ({formalism}, {strategy}) step {step}: {len(new)} QPs reached "
                    f"the backend but the level reports account for {len(calls)}: "
                    f"{[(s.level, s.status) for s in reports]}")
            for qp, (level, stage) in zip(new, calls):
                qp.step, qp.time, qp.level, qp.stage = step, t, level, stage
    summary = dict(scenario=config.name, formalism=formalism, strategy=strategy, steps=steps,
                   qps=len(observed), steps_with_qps=len({qp.step for qp in observed}),
                   levels=levels, hierarchy=tasks is not None,
                   failures=experiment.controller.failure_count)
    return observed, summary


def evenly_spaced_steps(counts: Mapping[int, int], quota: int) -> list[int]:
    """The most steps, evenly spaced among ``counts`` {step: QPs}, whose QPs fit in ``quota``."""
    steps = sorted(counts)
    best: list[int] = []
    for k in range(1, len(steps) + 1):
        chosen = sorted({steps[i] for i in np.round(np.linspace(0, len(steps) - 1, k)).astype(int)})
        if sum(counts[s] for s in chosen) <= quota:
            best = chosen
        elif best:
            break
    return best


def shares(available: Sequence[int], budget: int) -> list[int]:
    """Equal shares of ``budget`` over runs with ``available`` QPs, the remainder of the
    division to the first runs; what a run cannot use goes to the others (water filling)."""
    quota = [0] * len(available)
    open_runs = [i for i, a in enumerate(available) if a > 0]
    remaining = budget
    while open_runs and remaining > 0:
        share, extra = divmod(remaining, len(open_runs))
        wanted = {i: share + (k < extra) for k, i in enumerate(open_runs)}
        full = [i for i in open_runs if available[i] - quota[i] <= wanted[i]]
        if not full:
            for i in open_runs:
                quota[i] += wanted[i]
            break
        for i in full:
            remaining -= available[i] - quota[i]
            quota[i] = available[i]
        open_runs = [i for i in open_runs if i not in full]
    return quota


def reference_solution(qp: ObservedQP) -> tuple[dict[str, np.ndarray | None], str] | None:
    """(x, y, z, z_box, the backend that found them), or None if no backend did.

    The reference backend with the options the controller gave it; else the first of
    :data:`FALLBACK_BACKENDS` (their defaults) whose point meets the constraints as the
    controller requires (primal residual ≤ 10 ε · max(1, ‖h‖∞, ‖G x‖∞)).
    """
    solution = qpsolvers.solve_problem(qp.problem, REFERENCE_BACKEND, **qp.options)
    if solution.found:
        return ({"x": solution.x, "y": solution.y, "z": solution.z, "z_box": solution.z_box},
                REFERENCE_BACKEND)
    p = qp.problem
    for backend in FALLBACK_BACKENDS:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            solution = qpsolvers.solve_problem(p, backend)
        if not solution.found or solution.x is None or solution.z is None:
            continue
        scale = max(1.0, float(np.abs(p.h).max(initial=0.0)),
                    float(np.abs(p.G @ solution.x).max(initial=0.0)))
        if solution.primal_residual() <= 10.0 * qp.tolerance * scale:
            return ({"x": solution.x, "y": solution.y, "z": solution.z, "z_box": solution.z_box},
                    backend)
    return None


def record(configs: Sequence[Path], budget: int = DEFAULT_BUDGET,
           log=print) -> tuple[list[RecordedQP], list[dict]]:
    """The sampled test set of ``configs`` (module docstring) and one summary per run."""
    runs = []
    for path in configs:
        for formalism in FORMALISMS:
            for strategy in STRATEGIES:
                observed, summary = run_and_observe(path, formalism, strategy)
                log(f"  {summary['scenario']:12s} {formalism:6s} {strategy:12s} "
                    f"{summary['qps']:5d} QPs in {summary['steps_with_qps']:4d} of "
                    f"{summary['steps']} steps, levels {summary['levels']}, "
                    f"{summary['failures']} failures")
                runs.append((observed, summary))
    quotas = shares([len(observed) for observed, _ in runs], budget)
    records: list[RecordedQP] = []
    for (observed, summary), quota in zip(runs, quotas):
        counts: dict[int, int] = {}
        for qp in observed:
            counts[qp.step] = counts.get(qp.step, 0) + 1
        kept_steps = set(evenly_spaced_steps(counts, quota)) if quota else set()
        kept = [qp for qp in observed if qp.step in kept_steps]
        summary["kept_unsolved"] = summary["dropped_unsolved"] = 0
        for qp in kept:
            found = reference_solution(qp)
            if found is None:
                summary["dropped_unsolved"] += 1
                continue
            reference, backend = found
            summary["kept_unsolved"] += backend != REFERENCE_BACKEND
            records.append(RecordedQP(
                name=f"p{len(records):04d}", problem=qp.problem, scenario=summary["scenario"],
                step=qp.step, time=float(qp.time), formalism=summary["formalism"],
                strategy=summary["strategy"], level=qp.level, stage=qp.stage,
                tolerance=float(qp.tolerance), reference=reference, reference_backend=backend))
        summary["kept"] = len(kept) - summary["dropped_unsolved"]
    return records, [summary for _, summary in runs]


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configs", nargs="+", type=Path,
                        help="experiment files (default: the bundled ones of the docstring)")
    parser.add_argument("--budget", type=int, default=DEFAULT_BUDGET,
                        help=f"number of QPs to keep, about (default {DEFAULT_BUDGET})")
    parser.add_argument("--out", type=Path, default=DEFAULT_OUTPUT,
                        help=f"test set file (default {DEFAULT_OUTPUT.relative_to(ROOT)})")
    args = parser.parse_args(argv)
    from wbc import __version__

    configs = args.configs or default_configs()
    print(f"recording the QPs of {', '.join(p.stem for p in configs)} with {REFERENCE_BACKEND} "
          f"(OMP_NUM_THREADS={os.environ['OMP_NUM_THREADS']})")
    records, runs = record(configs, args.budget)
    command = " ".join(["python", "benchmarks/solvers/record.py",
                        *(sys.argv[1:] if argv is None else argv)])
    attrs = {"wbc_version": __version__,
             "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
             "generator": command.strip(), "configs": [p.stem for p in configs],
             "reference_backend": REFERENCE_BACKEND, "runs": runs}
    path = write_test_set(args.out, records, attrs)
    print(f"{len(records)} QPs written to {path} ({path.stat().st_size / 2**20:.2f} MiB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
