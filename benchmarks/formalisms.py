"""The two formalisms compared on the thesis's sequences (§3.5.1, Fig. 3.21).

Not a test. For each experiment (stand-up with transitional tasks, the walk with the
root task, the grab) and each cvxopt tolerance from 1e-6 to 1e-14, the full formalism X
runs the experiment closed loop and the action formalism χ computes its torques on the
same states (:func:`wbc.scenarios.comparison.run_in_lockstep`). Printed and plotted: the
mean control-step time of each formalism (model update + tasks and constraints + solve)
and the relative torque difference ‖τ_χ − τ_X‖ / ‖τ_X‖ (mean and largest over the steps).

Run: ``OMP_NUM_THREADS=1 python benchmarks/formalisms.py [--duration 3] [--out benchmarks/results]``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")  # before Pinocchio's OpenMP runtime starts

import platform  # noqa: E402
import warnings  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from chapter3 import bundled, command_line, write_results  # noqa: E402
from wbc.model.resources import data_dir  # noqa: E402
from wbc.scenarios.comparison import relative_torque_difference, run_in_lockstep, variant  # noqa: E402

EXPERIMENTS = ("standup_soft", "walking_pelvis_spine", "grab")
TOLERANCES = (1e-6, 1e-8, 1e-10, 1e-12, 1e-14)


def step_times(record) -> np.ndarray:
    return np.add(np.add(record.update_time, record.build_time), record.solve_time)


def compare(name: str, tolerance: float, duration: float | None) -> dict:
    path = data_dir("configs") / f"{name}.yaml"
    full = variant(path, formalism="full", backend="cvxopt", tolerance=tolerance, duration=duration)
    action = variant(path, formalism="action", backend="cvxopt", tolerance=tolerance,
                     duration=duration)
    records = run_in_lockstep(full, {"action": action})
    difference = relative_torque_difference(records["action"].torques, records["reference"].torques)
    return {
        "experiment": name, "tolerance": tolerance, "steps": len(difference),
        "full_step_mean": float(step_times(records["reference"]).mean()),
        "action_step_mean": float(step_times(records["action"]).mean()),
        "torque_difference_mean": float(difference.mean()),
        "torque_difference_max": float(difference.max()),
        "failures_full": records["reference"].failures, "failures_action": records["action"].failures,
    }


def plot(rows: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    figure = Figure(figsize=(10, 4.5), dpi=120)
    left, right = figure.subplots(1, 2)
    for name in dict.fromkeys(r["experiment"] for r in rows):
        mine = [r for r in rows if r["experiment"] == name]
        tolerances = [r["tolerance"] for r in mine]
        line, = left.plot(tolerances, [1e3 * r["full_step_mean"] for r in mine], "o-",
                          label=f"{name}, X")
        left.plot(tolerances, [1e3 * r["action_step_mean"] for r in mine], "s--",
                  color=line.get_color(), label=f"{name}, χ")
        right.plot(tolerances, [100 * r["torque_difference_mean"] for r in mine], "o-",
                   color=line.get_color(), label=f"{name} (mean)")
        right.plot(tolerances, [100 * r["torque_difference_max"] for r in mine], "v:",
                   color=line.get_color(), label=f"{name} (largest)")
    for ax in (left, right):
        ax.set_xscale("log")
        ax.set_xlabel("cvxopt tolerance")
        ax.invert_xaxis()
        ax.grid(alpha=0.3)
        ax.legend(fontsize="x-small")
    left.set_ylabel("mean control step [ms]")
    right.set_ylabel("‖τ_χ − τ_X‖ / ‖τ_X‖ [%]")
    right.set_yscale("log")
    right.axhline(1.0, color="k", lw=0.8, ls="--")
    figure.suptitle("Formalisms X and χ (thesis Fig. 3.21), OMP_NUM_THREADS=1")
    figure.tight_layout()
    figure.savefig(path)


def main() -> None:
    args = command_line(__doc__.splitlines()[0], EXPERIMENTS)
    warnings.simplefilter("ignore", RuntimeWarning)  # failed QPs are counted in the table
    rows = []
    print(f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"OMP_NUM_THREADS={os.environ['OMP_NUM_THREADS']}")
    print(f"{'experiment':22s} {'tolerance':>9s} {'X [ms]':>8s} {'χ [ms]':>8s} "
          f"{'Δτ mean':>9s} {'Δτ max':>9s} {'fail X/χ':>8s}")
    for name in bundled(args.experiments):
        for tolerance in TOLERANCES:
            row = compare(name, tolerance, args.duration)
            rows.append(row)
            print(f"{name:22s} {tolerance:9.0e} {1e3 * row['full_step_mean']:8.2f} "
                  f"{1e3 * row['action_step_mean']:8.2f} {row['torque_difference_mean']:9.2e} "
                  f"{row['torque_difference_max']:9.2e} "
                  f"{row['failures_full']:>3d}/{row['failures_action']:<3d}", flush=True)
    write_results(args.out, "formalisms", rows, lambda path: plot(rows, path))


if __name__ == "__main__":
    main()
