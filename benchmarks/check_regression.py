"""Compare the control-step medians with the committed baseline; fail on a slowdown.

Runs the measurement of ``benchmarks/control_step.py`` (every backend of the baseline
that is installed, both cases, the same number of steps) and compares each median
control step with ``benchmarks/baseline/control_step.json``: the exit status is 1 when
one grew by more than ``--tolerance`` (default 30 %), 0 otherwise. ``--update``
rewrites the baseline from this run instead. Not run in CI: the figures depend on the
machine, and a shared machine's load moves them (compare runs made on the same one).

Run: ``OMP_NUM_THREADS=1 python benchmarks/check_regression.py [--update] [--tolerance 0.3]``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")  # before Pinocchio's OpenMP runtime starts

import argparse  # noqa: E402
import json  # noqa: E402
import sys  # noqa: E402
from pathlib import Path  # noqa: E402

from control_step import CASES, run  # noqa: E402

from wbc.solvers import available_backends  # noqa: E402

BASELINE = Path(__file__).resolve().parent / "baseline" / "control_step.json"


def compare(baseline: dict, current: dict, tolerance: float) -> list[str]:
    """One line per (case, backend) of both runs; lines of regressions start with 'SLOWER'."""
    before = {(r["case"], r["backend"]): r for r in baseline["results"]}
    lines = []
    for result in current["results"]:
        key = (result["case"], result["backend"])
        if key not in before:
            lines.append(f"new      {key[0]:<12} {key[1]:<9} {result['median_us']:8.0f} µs")
            continue
        old, new = before[key]["median_us"], result["median_us"]
        ratio = new / old
        flag = "SLOWER" if ratio > 1.0 + tolerance else "ok"
        lines.append(f"{flag:<8} {key[0]:<12} {key[1]:<9} {old:8.0f} -> {new:8.0f} µs "
                     f"({ratio:5.2f}×)")
    return lines


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--update", action="store_true", help="rewrite the baseline from this run")
    parser.add_argument("--tolerance", type=float, default=0.3,
                        help="allowed relative growth of a median (default 0.3)")
    parser.add_argument("--steps", type=int, default=None,
                        help="control steps per run (default: the baseline's)")
    parser.add_argument("--baseline", type=Path, default=BASELINE)
    args = parser.parse_args()
    baseline = None
    if args.baseline.is_file():
        baseline = json.loads(args.baseline.read_text(encoding="utf-8"))
    elif not args.update:
        print(f"no baseline at {args.baseline}: run with --update first", file=sys.stderr)
        return 2
    installed = available_backends()
    if baseline is not None and not args.update:
        backends = sorted({r["backend"] for r in baseline["results"]} & set(installed))
        steps = args.steps or baseline["results"][0]["steps"]
    else:
        backends, steps = installed, args.steps or 300
    current = run(backends, CASES, steps)
    if args.update:
        args.baseline.parent.mkdir(parents=True, exist_ok=True)
        args.baseline.write_text(json.dumps(current, indent=2) + "\n", encoding="utf-8")
        print(f"baseline written to {args.baseline} ({len(current['results'])} medians)")
        return 0
    info = baseline["machine"]
    print(f"baseline: {info['platform']}, {info['cpu_count']} CPUs, "
          f"OMP_NUM_THREADS={info['omp_num_threads']}")
    lines = compare(baseline, current, args.tolerance)
    print("\n".join(lines))
    slower = [line for line in lines if line.startswith("SLOWER")]
    if slower:
        print(f"{len(slower)} median(s) grew by more than {args.tolerance:.0%}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
