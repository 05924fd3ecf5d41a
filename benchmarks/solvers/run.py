"""The solver comparison: every backend on the controller's recorded QPs, then in the loop.

Reads the test set (``benchmarks/data/wbc_qps_v1.h5``; ``--record`` first regenerates it
from the bundled configs), solves every QP with every backend in each setting
(:mod:`evaluate`), runs the closed-loop comparison (:mod:`closed_loop`) and writes
``solvers.md`` and ``solvers.png`` into ``--out``. ``wbc bench solvers`` runs this script.

Run from the repository root::

    OMP_NUM_THREADS=1 python benchmarks/solvers/run.py [--record] [--settings default ...]
        [--backends daqp quadprog ...] [--out benchmarks/results] [--repeats 11]
        [--problems N] [--skip-closed-loop]
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")  # before Pinocchio's OpenMP runtime starts

import argparse  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from collections.abc import Sequence  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from evaluate import SETTINGS, evaluate  # noqa: E402
from qp_set import read_test_set  # noqa: E402
from record import DEFAULT_OUTPUT, ROOT  # noqa: E402
from record import main as record_main  # noqa: E402
from report import plot_runtimes, write_report  # noqa: E402

DEFAULT_RESULTS = ROOT / "benchmarks" / "results"


def _log(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def evenly_spaced(problems: Sequence, count: int | None) -> list:
    """``count`` problems spread over the test set (all of them if None)."""
    if count is None or count >= len(problems):
        return list(problems)
    indices = np.unique(np.round(np.linspace(0, len(problems) - 1, count)).astype(int))
    return [problems[i] for i in indices]


def main(argv: Sequence[str] | None = None) -> int:
    from wbc.solvers import available_backends

    installed = available_backends()
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--record", action="store_true",
                        help="regenerate the test set from the bundled configs first")
    parser.add_argument("--settings", nargs="+", choices=SETTINGS, default=list(SETTINGS))
    parser.add_argument("--backends", nargs="+", choices=installed, default=installed)
    parser.add_argument("--out", type=Path, default=DEFAULT_RESULTS,
                        help="folder of solvers.md and solvers.png (default benchmarks/results)")
    parser.add_argument("--test-set", type=Path, default=DEFAULT_OUTPUT, help="QP test set file")
    parser.add_argument("--repeats", type=int, default=11, help="solves per problem (median)")
    parser.add_argument("--problems", type=int, help="use this many problems, evenly spaced")
    parser.add_argument("--skip-closed-loop", action="store_true",
                        help="only the QP test set, not the closed-loop runs")
    args = parser.parse_args(argv)
    command = " ".join(["wbc bench solvers", *(sys.argv[1:] if argv is None else argv)])
    if args.record:
        record_main([] if args.test_set == DEFAULT_OUTPUT else ["--out", str(args.test_set)])
    test_set = read_test_set(args.test_set)
    problems = evenly_spaced(test_set.problems, args.problems)
    _log(f"{len(problems)} QPs × {len(args.backends)} backends × {len(args.settings)} settings, "
         f"{args.repeats} repeats (OMP_NUM_THREADS={os.environ['OMP_NUM_THREADS']})")
    start = time.perf_counter()
    evaluation = evaluate(problems, args.backends, args.settings, args.repeats, progress=_log)
    _log(f"test set solved in {time.perf_counter() - start:.0f} s")
    closed_loop = None
    if not args.skip_closed_loop:
        from closed_loop import CONFIGS, run_closed_loop

        closed_loop = []
        for name in CONFIGS:
            closed_loop += run_closed_loop(ROOT / "configs" / f"{name}.yaml", args.backends, _log)
    try:
        shown = args.test_set.resolve().relative_to(ROOT)
    except ValueError:
        shown = args.test_set
    attrs = {**test_set.attrs, "file": str(shown)}
    plot = plot_runtimes(evaluation, args.out / "solvers.png")
    report = write_report(args.out / "solvers.md", evaluation, problems, attrs, closed_loop,
                          plot, command)
    print(f"wrote {report} and {plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
