"""The benchmark's report: Markdown tables per setting, the closed-loop table, the machine,
the library versions, and a plot of the runtime distributions."""

from __future__ import annotations

import datetime
import importlib.metadata
import math
import os
import platform
from collections import Counter
from collections.abc import Mapping, Sequence
from pathlib import Path


from evaluate import SHIFT, TIME_LIMIT, TOLERANCES, Evaluation, is_success, summarize

#: Distribution that ships each backend (for its version).
DISTRIBUTIONS = {"clarabel": "clarabel", "cvxopt": "cvxopt", "daqp": "daqp", "osqp": "osqp",
                 "piqp": "piqp", "proxqp": "proxsuite", "quadprog": "quadprog"}
SETTING_TITLES = {"default": "Default", "high_accuracy": "High accuracy",
                  "low_accuracy": "Low accuracy"}
SETTING_COLUMNS = ("success (%)", "runtime (shm)", "primal residual (shm)",
                   "dual residual (shm)", "duality gap (shm)", "median [µs]", "p99 [µs]",
                   "primal residual (median)", "dual residual (median)", "duality gap (median)")
CLOSED_LOOP_COLUMNS = ("backend", "ε", "expect passed", "QP failures", "step mean [µs]",
                       "step median [µs]", "step p99 [µs]", "max ‖Δτ‖∞ replayed [N·m]",
                       "replay QP failures", "max ‖Δτ‖∞ closed loop [N·m]")


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def machine() -> dict[str, str]:
    return {"CPU": cpu_model(), "cores": str(os.cpu_count()),
            "OMP_NUM_THREADS": os.environ.get("OMP_NUM_THREADS", "(unset)"),
            "Python": platform.python_version(),
            "system": f"{platform.system()} {platform.release()}"}


def versions(backends: Sequence[str]) -> dict[str, str]:
    """{package: version} of qpsolvers, each backend's distribution, numpy, scipy and wbc."""
    packages = {"qpsolvers": "qpsolvers"}
    packages.update({b: DISTRIBUTIONS.get(b, b) for b in backends})
    packages.update({"numpy": "numpy", "scipy": "scipy", "wbc": "wbc"})
    found = {}
    for label, distribution in packages.items():
        try:
            version = importlib.metadata.version(distribution)
        except importlib.metadata.PackageNotFoundError:
            version = "not installed"
        found[label if label == distribution else f"{label} ({distribution})"] = version
    return found


def _number(value: float, digits: int = 1, scientific_above: float = 1e4) -> str:
    """Fixed point, or scientific from ``scientific_above`` on (the means of failures
    reach 1e10)."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "—"
    if math.isinf(value):
        return "∞"
    return f"{value:.{digits}f}" if abs(value) < scientific_above else f"{value:.1e}"


def _microseconds(value: float) -> str:
    return _number(value, 0, scientific_above=math.inf)


def _scientific(value: float) -> str:
    if value is None or math.isnan(value):
        return "—"
    return "∞" if math.isinf(value) else f"{value:.1e}"


def _table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |",
             "|" + "|".join(":---" if i == 0 else "---:" for i in range(len(header))) + "|"]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines)


def setting_table(evaluation: Evaluation, setting: str) -> str:
    """Markdown table of one setting: one row per backend (columns: SETTING_COLUMNS)."""
    rows = []
    for backend, s in summarize(evaluation, setting).items():
        rows.append([backend, _number(s.success_rate), _number(s.runtime_shm),
                     _number(s.primal_shm), _number(s.dual_shm), _number(s.gap_shm),
                     _microseconds(s.runtime_median_us), _microseconds(s.runtime_p99_us),
                     _scientific(s.primal_median), _scientific(s.dual_median),
                     _scientific(s.gap_median)])
    return _table(("backend", *SETTING_COLUMNS), rows)


def closed_loop_table(results: Sequence, scenario: str) -> str:
    rows = []
    for r in results:
        if r.scenario != scenario:
            continue
        rows.append([r.backend, f"{r.tolerance:.0e}", "yes" if r.passed else "**no**",
                     str(r.qp_failures), _microseconds(r.step_mean_us),
                     _microseconds(r.step_median_us), _microseconds(r.step_p99_us),
                     _scientific(r.replay_torque_error),
                     str(r.replay_failures), _scientific(r.closed_loop_torque_error)])
    return _table(CLOSED_LOOP_COLUMNS, rows)


def composition_table(problems: Sequence, reference_backend: str = "daqp") -> str:
    """Counts of the test set by scenario, formalism, strategy, level and stage, with sizes
    and how many the recording backend did not solve in the loop."""
    groups: dict[tuple, list] = {}
    for record in problems:
        key = (record.scenario, record.formalism, record.strategy, record.level, record.stage)
        groups.setdefault(key, []).append(record)
    rows = []
    for key, records in groups.items():
        n = sorted({r.size[0] for r in records})
        m = sorted({r.size[1] for r in records})
        unsolved = sum(r.reference_backend != reference_backend for r in records)
        rows.append([*map(str, key), str(len(records)),
                     f"{n[0]}–{n[-1]}" if len(n) > 1 else str(n[0]),
                     f"{m[0]}–{m[-1]}" if len(m) > 1 else str(m[0]), str(unsolved)])
    return _table(("scenario", "formalism", "strategy", "level", "stage", "QPs", "variables",
                   "inequalities", f"{reference_backend} failed"), rows)


def failure_notes(evaluation: Evaluation) -> list[str]:
    """Per setting and backend, why its failures failed (counts of the reasons)."""
    notes = []
    for (setting, backend), outcomes in evaluation.outcomes.items():
        tolerance = TOLERANCES[setting]
        reasons: Counter = Counter()
        for o in outcomes:
            if is_success(o, tolerance):
                continue
            if not o.found:
                reasons[o.status.split(":")[0]] += 1
            elif o.runtime > TIME_LIMIT:
                reasons["over the time limit"] += 1
            else:
                worst = max((("primal residual", o.primal), ("dual residual", o.dual),
                             ("duality gap", o.gap)), key=lambda item: item[1] / tolerance)
                reasons[f"{worst[0]} above {tolerance:g}"] += 1
        if reasons:
            text = ", ".join(f"{count} {reason}" for reason, count in reasons.most_common())
            notes.append(f"- {SETTING_TITLES[setting]}, {backend}: {text}.")
    return notes


def plot_runtimes(evaluation: Evaluation, path: Path) -> Path:
    """Box plots of the runtimes [µs] per backend, one panel per setting; the failures'
    share is written under each box."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    settings = evaluation.settings
    backends = evaluation.backends
    figure, axes = plt.subplots(1, len(settings), figsize=(4.2 * len(settings), 4.2),
                                sharey=True, squeeze=False)
    for ax, setting in zip(axes[0], settings):
        tolerance = TOLERANCES[setting]
        data, labels = [], []
        for backend in backends:
            outcomes = evaluation.outcomes[setting, backend]
            times = [1e6 * o.runtime for o in outcomes if o.found] or [math.nan]
            failed = sum(not is_success(o, tolerance) for o in outcomes)
            data.append(times)
            labels.append(f"{backend}\n{100 * failed / len(outcomes):.0f} % fail")
        ax.boxplot(data, whis=(1, 99), showfliers=True, flierprops={"markersize": 2})
        ax.set_xticks(range(1, len(labels) + 1), labels, rotation=60, fontsize=8)
        ax.set_yscale("log")
        ax.set_title(f"{SETTING_TITLES[setting]} (tolerance {tolerance:g})", fontsize=10)
        ax.grid(True, which="both", axis="y", alpha=0.3)
    axes[0][0].set_ylabel("runtime of the solves that found a point [µs]")
    figure.suptitle(f"Backends on the controller's QPs ({len(evaluation.problems)} QPs, "
                    f"median of {evaluation.repeats} cold solves; whiskers p1–p99)", fontsize=11)
    figure.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path


def write_report(path: Path, evaluation: Evaluation, problems: Sequence,
                 test_set: Mapping, closed_loop: Sequence | None = None,
                 plot: Path | None = None, command: str = "") -> Path:
    """Write the Markdown report to ``path`` (and nothing else)."""
    date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    lines = ["# QP backends on the controller's own QPs", ""]
    lines += [_table(("", ""), [
        ["date", date],
        ["test set", f"`{test_set.get('file', '')}` (format v{test_set.get('version')}, "
                     f"recorded {test_set.get('date')} by wbc {test_set.get('wbc_version')}): "
                     f"{len(problems)} QPs"],
        ["recorded by", f"`{test_set.get('generator', '')}`"],
        ["run by", f"`{command}`" if command else "—"],
        ["repeats", f"{evaluation.repeats} cold solves per problem, backend and setting"],
        *[[key, value] for key, value in machine().items()],
    ]), ""]
    lines += ["## Method", "",
              "The QPs are those the LQP controller handed to its backend (daqp) in closed loop "
              "(`benchmarks/solvers/record.py`), each stage of the two-stage least-squares solve "
              "and each level of a cascade; the backends see them exactly as daqp did, cold.",
              "",
              "- **Settings** (qpbenchmark's): *default* = each backend's own defaults "
              "(`qpsolvers.solve_problem` with no option); *high accuracy* = ε 1e-9 and *low "
              "accuracy* = ε 1e-3, mapped onto each backend's options by "
              "`SolverSettings(backend, ε).backend_options` and called as the controller calls "
              "them (wbc's adapters for cvxopt and proxqp).",
              "- **Success**: a finite x is returned within the time limit and its primal "
              "residual, dual residual and duality gap (`qpsolvers.Solution`, from the returned "
              "x, y, z, z_box, the same for every backend) are all below the setting's "
              "tolerance: 1 for *default* (qpbenchmark's default-setting tolerances, "
              "`qpbenchmark/test_set.py`), ε otherwise. These are absolute criteria; wbc's "
              "mapping sets the backends' relative tolerances to ε as well, so a backend may "
              "stop on its relative criterion with an absolute residual above ε.",
              f"- **Shifted geometric means** (shift {SHIFT:g}) of the runtime [s] and of the "
              "residuals, divided by the best backend's (1.0 is the best; with values far "
              "below the shift they behave as arithmetic means). A failure counts at the time "
              f"limit of {TIME_LIMIT:g} s (ten control periods) in the runtime mean; a solve "
              "that found nothing counts at the setting's tolerance in the residual means "
              "(qpbenchmark's rule), one that found an inaccurate point with its own "
              "residuals. Residuals below the rounding level of the problem's data, "
              "ε_mach · max(1, ‖q‖∞, ‖h‖∞, ‖b‖∞, finite bounds), count as that level, so that "
              "exact answers tie (an interior point's primal residual is exactly 0).",
              "- **Median, p99 [µs] and residual medians**: over the solves that found a "
              "point. Runtime: wall clock of the backend call (qpsolvers' conversion "
              "included), median of the repeats, made in interleaved rounds; "
              "`OMP_NUM_THREADS=1`; shared machine, so compare ratios rather than absolute "
              "times.", ""]
    lines += ["## Results by setting", ""]
    for setting in evaluation.settings:
        lines += [f"### {SETTING_TITLES[setting]} settings", "",
                  setting_table(evaluation, setting), ""]
    notes = failure_notes(evaluation)
    if notes:
        lines += ["Why the failures failed:", "", *notes, ""]
    if plot is not None:
        lines += [f"![Runtimes per backend and setting]({plot.name})", ""]
    if closed_loop:
        lines += ["## Closed loop", "",
                  "Each backend drives the experiment end to end with the tolerance of "
                  "`wbc.solvers.FINEST_TOLERANCE` (`benchmarks/solvers/closed_loop.py`): "
                  "its `expect` verdict, failed QPs and control-step times (`metrics.json`). "
                  "*Replayed*: the largest torque difference to the reference run (daqp, "
                  "ε = 1e-10) with the world set to the reference run's logged state before "
                  "every step, so that every backend answers the same control problems. "
                  "*Closed loop*: the same difference along each backend's own run, which "
                  "also contains the divergence of the trajectories.", ""]
        for scenario in dict.fromkeys(r.scenario for r in closed_loop):
            peak = next(r.reference_peak_torque for r in closed_loop if r.scenario == scenario)
            lines += [f"### {scenario}", "", f"Largest reference torque ‖τ_ref‖∞: {peak:.3g} N·m.",
                      "", closed_loop_table(closed_loop, scenario), ""]
            errors = [f"- {r.backend}: {r.error}" for r in closed_loop
                      if r.scenario == scenario and r.error]
            lines += [*errors, ""] if errors else []
    lines += ["## Test set", "",
              composition_table(problems, test_set.get("reference_backend", "daqp")), ""]
    runs = test_set.get("runs") or []
    if runs:
        lines += ["QPs reaching the backend in each recorded run (all steps), the steps whose "
                  "QP failed (the controller applied its fallback), and the QPs kept:", "",
                  _table(("scenario", "formalism", "strategy", "levels", "steps",
                          "steps with QPs", "QPs", "failed steps", "kept"),
                         [[r["scenario"], r["formalism"], r["strategy"], str(r["levels"]),
                           str(r["steps"]), str(r["steps_with_qps"]), str(r["qps"]),
                           str(r["failures"]), str(r.get("kept", ""))] for r in runs]), ""]
    lines += ["## Versions", "",
              _table(("package", "version"),
                     [[k, v] for k, v in versions(evaluation.backends).items()]), ""]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines))
    return path

