"""Transitions in the task set, weighted vs hierarchical strategy (thesis §3.4.1, Fig. 3.18).

Run: ``OMP_NUM_THREADS=1 python benchmarks/task_transitions.py [--out DIR] [--results DIR]``.
Runs ``configs/transitions_weighted.yaml`` and ``configs/transitions_hierarchical.yaml``
(the same grab, carry and put-down sequence: weights moved over 0.5 s, or priority
levels switched at once). Writes each run's folder under DIR (default: a temporary
one), and ``task_transitions.png`` (Fig. 3.18: importances over torques, side by side)
and ``task_transitions.json`` in the results folder (default: ``benchmarks/results``).
Prints per run the QP failures, the box's distance to its target place and the largest
per-step torque jump, and the ratio of the two runs' largest jumps (the weighted run's
should be at most a third of the hierarchical one's).
"""

from __future__ import annotations

import argparse
import os
import tempfile
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")  # before Pinocchio's OpenMP runtime starts

from chapter3 import RESULTS, write_results  # noqa: E402
from wbc.plots.task_transitions import plot_task_transitions  # noqa: E402
from wbc.scenarios import Experiment  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
CONFIGS = {
    "weighted": ROOT / "configs" / "transitions_weighted.yaml",
    "hierarchical": ROOT / "configs" / "transitions_hierarchical.yaml",
}
SUMMARY = ("qp_failures", "first_failure_time", "box_target_error", "closure_violation",
           "max_torque_jump", "max_torque_jump_time", "max_torque_jump_joint", "wall_time")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=None,
                        help="folder of the runs (default: a temporary one)")
    parser.add_argument("--results", type=Path, default=RESULTS,
                        help="folder of the figure and the summary")
    args = parser.parse_args()
    out = args.out or Path(tempfile.mkdtemp(prefix="wbc-transitions-"))
    print(f"OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS')}; output in {out}")
    metrics = {}
    for strategy, config in CONFIGS.items():
        result = Experiment.from_file(config).run(out / strategy)
        metrics[strategy] = result.metrics
        m = result.metrics
        print(f"{strategy:>12}: {m['qp_failures']} failed QP steps (first at "
              f"{m['first_failure_time']} s), box {m['box_target_error']} m from its target, "
              f"largest torque jump {m['max_torque_jump']:.3f} N·m at {m['max_torque_jump_time']} s "
              f"({m['max_torque_jump_joint']}), {m['wall_time']:.1f} s wall"
              + (f"; {result.error}" if result.error else ""))
    ratio = metrics["weighted"]["max_torque_jump"] / metrics["hierarchical"]["max_torque_jump"]
    print(f"torque jump ratio weighted / hierarchical: {ratio:.3f} (criterion: ≤ 1/3)")
    summary = {strategy: {key: m[key] for key in SUMMARY} for strategy, m in metrics.items()}
    summary["torque_jump_ratio"] = ratio
    write_results(args.results, "task_transitions", summary, lambda path: plot_task_transitions(
        [out / s / "log.h5" for s in CONFIGS], path, list(CONFIGS),
        "Fig. 3.18: transitions in the task set"))


if __name__ == "__main__":
    main()
