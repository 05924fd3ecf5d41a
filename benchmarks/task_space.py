"""The task-space dynamics representation against the plain one (§3.5.2, Fig. 3.22).

Not a test. For each experiment, the four cases (K_H, K_N) ∈ {(I, I), (Λ, √Λ⁻¹)} × {X, χ}
run closed loop with cvxopt at 1e-10 (as the thesis); the mean control step is split
into the update of the robot state (model update), the update of the tasks (tasks and
constraints, formalism), and the solve, drawn as stacked bars. Every run must succeed.

Run: ``OMP_NUM_THREADS=1 python benchmarks/task_space.py [--duration 3] [--out benchmarks/results]``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")  # before Pinocchio's OpenMP runtime starts

import warnings  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

from chapter3 import bundled, command_line, write_results  # noqa: E402
from wbc.model.resources import data_dir  # noqa: E402
from wbc.scenarios.comparison import StepRecord, variant  # noqa: E402

EXPERIMENTS = ("standup_soft", "walking_pelvis_spine", "grab")
CASES = {  # label: (task-space representation, formalism)
    "1: I, I, X": (False, "full"), "2: I, I, χ": (False, "action"),
    "3: Λ, √Λ⁻¹, X": (True, "full"), "4: Λ, √Λ⁻¹, χ": (True, "action"),
}


def run_case(name: str, task_space: bool, formalism: str, duration: float | None,
             backend: str = "cvxopt", tolerance: float = 1e-10) -> dict:
    experiment = variant(data_dir("configs") / f"{name}.yaml", formalism=formalism,
                         backend=backend, tolerance=tolerance, task_space=task_space,
                         duration=duration)
    record = StepRecord()
    steps = int(round(experiment.config.duration / experiment.config.dt))
    for _ in range(steps):
        experiment.step()
        record.add(experiment)
    return {"experiment": name, "task_space": task_space, "formalism": formalism,
            "steps": steps, "failures": record.failures,
            "update": float(np.mean(record.update_time)), "tasks": float(np.mean(record.build_time)),
            "solve": float(np.mean(record.solve_time)),
            "root_drop": float(experiment.q0[2] - experiment.world.q[2])}


def plot(rows: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    names = list(dict.fromkeys(r["experiment"] for r in rows))
    figure = Figure(figsize=(10, 4.5), dpi=120)
    ax = figure.subplots()
    width = 0.8 / len(CASES)
    for c, (label, (task_space, formalism)) in enumerate(CASES.items()):
        mine = [next(r for r in rows if r["experiment"] == n and r["task_space"] == task_space
                     and r["formalism"] == formalism) for n in names]
        x = np.arange(len(names)) + (c - (len(CASES) - 1) / 2) * width
        bottom = np.zeros(len(names))
        for part, colour in (("update", "tab:green"), ("tasks", "tab:blue"), ("solve", "tab:red")):
            values = np.array([1e3 * r[part] for r in mine])
            ax.bar(x, values, width * 0.9, bottom=bottom, color=colour,
                   label=part if c == 0 else None, edgecolor="k", lw=0.3)
            bottom += values
        for xi, top in zip(x, bottom):
            ax.text(xi, top, label.split(":")[0], ha="center", va="bottom", fontsize=7)
    ax.set_xticks(np.arange(len(names)), names)
    ax.set_ylabel("mean control step [ms]")
    ax.legend(title="cases 1-4: (K_H, K_N, formalism)", fontsize="small")
    ax.grid(axis="y", alpha=0.3)
    figure.suptitle("Task-space dynamics representation (thesis Fig. 3.22): "
                    + ", ".join(CASES), fontsize=9)
    figure.tight_layout()
    figure.savefig(path)


def main() -> None:
    args = command_line(__doc__.splitlines()[0], EXPERIMENTS)
    warnings.simplefilter("ignore", RuntimeWarning)
    rows = []
    print(f"OMP_NUM_THREADS={os.environ['OMP_NUM_THREADS']}; cvxopt, tolerance 1e-10")
    for name in bundled(args.experiments):
        for label, (task_space, formalism) in CASES.items():
            row = run_case(name, task_space, formalism, args.duration)
            rows.append(row)
            total = row["update"] + row["tasks"] + row["solve"]
            print(f"{name:22s} {label:16s} update {1e3 * row['update']:6.2f}  tasks "
                  f"{1e3 * row['tasks']:6.2f}  solve {1e3 * row['solve']:6.2f}  total "
                  f"{1e3 * total:6.2f} ms  failures {row['failures']}", flush=True)
    write_results(args.out, "task_space", rows, lambda path: plot(rows, path))


if __name__ == "__main__":
    main()
