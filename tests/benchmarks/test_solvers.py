"""The solver benchmark: its recorded test set, its scoring rules, its report, its command."""

from __future__ import annotations

import datetime
import math

import numpy as np
import pytest
import qpsolvers
import yaml

from closed_loop import ClosedLoopResult, run_closed_loop
from evaluate import (
    SETTINGS,
    TIME_LIMIT,
    TOLERANCES,
    Evaluation,
    Outcome,
    backend_call,
    evaluate,
    is_success,
    rounding_level,
    score,
    shifted_geometric_mean,
    summarize,
    timed_solve,
)
from qp_set import VERSION, RecordedQP, read_test_set, write_test_set
from record import (
    DEFAULT_OUTPUT,
    ROOT,
    backend_calls,
    evenly_spaced_steps,
    hierarchy,
    record,
    shares,
)
from report import SETTING_COLUMNS, closed_loop_table, plot_runtimes, write_report
from run import evenly_spaced
from wbc.cli import main
from wbc.solvers import LevelStatistics, available_backends

BACKENDS = available_backends()


def _solution(problem: qpsolvers.Problem, reference) -> qpsolvers.Solution:
    solution = qpsolvers.Solution(problem)
    solution.found = True
    for name in ("x", "y", "z", "z_box"):
        setattr(solution, name, reference.get(name))
    return solution


# --- the recorded test set -----------------------------------------------------------------


def test_the_test_set_file_loads_with_its_metadata(test_set):
    attrs = test_set.attrs
    assert attrs["format"] == "wbc.qps" and attrs["version"] == VERSION == 1
    assert attrs["wbc_version"]
    assert datetime.datetime.fromisoformat(attrs["date"]).tzinfo is not None
    assert attrs["generator"].startswith("python benchmarks/solvers/record.py")
    assert attrs["reference_backend"] == "daqp"
    assert {"standing", "swinging", "walking"} <= set(attrs["configs"])
    assert attrs["count"] == len(test_set.problems) >= 50
    assert DEFAULT_OUTPUT.stat().st_size < 8 * 2**20, "the test set stays a few MiB"
    kept = sum(run["kept"] for run in attrs["runs"])
    assert kept == len(test_set.problems)
    scenarios = {record.scenario for record in test_set.problems}
    assert {"walking"} <= scenarios <= set(attrs["configs"])


def test_each_problem_is_labelled_and_its_shapes_are_consistent(test_set):
    names = [record.name for record in test_set.problems]
    assert len(set(names)) == len(names)
    for record in test_set.problems:
        p = record.problem
        n = p.q.shape[0]
        assert p.P.shape == (n, n) and np.array_equal(p.P, p.P.T), record.name
        assert np.linalg.eigvalsh(p.P).min() > 0.0, f"{record.name}: P must be positive definite"
        for matrix, vector in (("G", "h"), ("A", "b")):
            M, v = getattr(p, matrix), getattr(p, vector)
            assert (M is None) == (v is None), record.name
            if M is not None:
                assert M.shape == (v.shape[0], n), record.name
        for bound in ("lb", "ub"):
            if getattr(p, bound) is not None:
                assert getattr(p, bound).shape == (n,), record.name
        assert record.formalism in ("full", "action") and record.stage in (1, 2)
        assert record.strategy in ("weighted", "hierarchical") and record.level >= 0
        if record.strategy == "weighted":
            assert record.level == 0, record.name
        assert record.time == pytest.approx(0.01 * record.step, abs=1e-9), record.name
        assert 0.0 < record.tolerance <= 1e-8
        assert record.reference["x"].shape == (n,), record.name


def test_each_reference_solution_is_feasible_and_optimal(test_set):
    """Every stored reference meets the QP's constraints to the accuracy the controller
    accepts (10 ε · scale, ``wbc.solvers.SolverSettings``) with non-negative multipliers;
    daqp's, the recording backend's, is a KKT point: stationarity and complementarity at
    rounding level. (Where daqp failed in the loop another backend's point is stored.)"""
    for record in test_set.problems:
        p, reference = record.problem, record.reference
        solution = _solution(p, reference)
        x = reference["x"]
        scale = max(1.0, float(np.abs(p.h).max()), float(np.abs(p.G @ x).max()))
        assert solution.primal_residual() <= 10.0 * record.tolerance * scale, record.name
        assert np.all(reference["z"] >= 0.0), record.name
        if record.reference_backend != "daqp":
            assert record.reference_backend in ("quadprog", "clarabel", "piqp"), record.name
            continue
        dual_scale = max(1.0, float(np.abs(p.G.T @ reference["z"]).max()))
        assert solution.dual_residual() <= 1e-9 * dual_scale, record.name
        gap_scale = max(1.0, abs(float(p.h @ reference["z"])), float(x @ p.P @ x))
        assert solution.duality_gap() <= 1e-9 * gap_scale, record.name
    fallbacks = sum(record.reference_backend != "daqp" for record in test_set.problems)
    assert fallbacks == sum(run["kept_unsolved"] for run in test_set.attrs["runs"])


def test_a_test_set_file_round_trips_exactly(tmp_path, rng):
    n, m = 5, 7
    P = np.diag(rng.uniform(0.5, 2.0, n))
    G, h = rng.normal(size=(m, n)), rng.uniform(0.1, 1.0, m)
    problem = qpsolvers.Problem(P, np.zeros(n), G, h, lb=-np.ones(n))
    records = [RecordedQP(name="p0000", problem=problem,
                          scenario="walking", step=3, time=0.03, formalism="action",
                          strategy="hierarchical", level=1, stage=2, tolerance=1e-10,
                          reference={"x": rng.normal(size=n), "z": rng.uniform(size=m)})]
    path = write_test_set(tmp_path / "set.h5", records,
                          {"wbc_version": "0", "configs": ["walking"]})
    loaded = read_test_set(path)
    assert loaded.attrs["configs"] == ["walking"] and loaded.attrs["count"] == 1
    record = loaded.problems[0]
    for name in ("P", "q", "G", "h", "lb"):
        assert np.array_equal(getattr(record.problem, name), getattr(records[0].problem, name))
    assert record.problem.A is None and record.problem.ub is None
    assert np.array_equal(record.reference["z"], records[0].reference["z"])
    assert (record.scenario, record.step, record.level, record.stage) == ("walking", 3, 1, 2)


def test_the_recorder_is_deterministic_and_labels_every_backend_call(tmp_path):
    """Two recordings of the first 0.3 s of the walk give the same QPs, bit for bit."""
    document = yaml.safe_load((ROOT / "configs" / "walking.yaml").read_text())
    document["duration"] = 0.3
    config = tmp_path / "walking.yaml"
    config.write_text(yaml.safe_dump(document))
    first, runs = record([config], budget=12, log=lambda message: None)
    second, _ = record([config], budget=12, log=lambda message: None)
    assert len(first) == len(second) == sum(run["kept"] for run in runs) > 0
    assert all(run["levels"] == (2 if run["strategy"] == "hierarchical" else 1) for run in runs)
    for a, b in zip(first, second):
        assert (a.step, a.level, a.stage, a.formalism, a.strategy) == \
               (b.step, b.level, b.stage, b.formalism, b.strategy)
        assert np.array_equal(a.problem.G, b.problem.G) and np.array_equal(a.problem.h, b.problem.h)
        assert np.array_equal(a.reference["x"], b.reference["x"])


def test_backend_calls_follow_the_level_reports():
    def level(index: int, stages: tuple[int, ...]) -> LevelStatistics:
        return LevelStatistics(level=index, success=True, status="solved", primal_residual=0.0,
                               solve_time=1e-4 * len(stages), iterations=None, equality_rows=0,
                               dropped_rows=0, stages=stages)

    # no backend; stage 1 then 2; stage 1 alone; a level failed at stage 1 and solved again
    reports = [level(0, ()), level(1, (1, 2)), level(2, (1,)), level(3, (1, 1, 2))]
    assert backend_calls(reports) == [(1, 1), (1, 2), (2, 1), (3, 1), (3, 1), (3, 2)]


def test_the_hierarchy_puts_joint_space_tasks_below_the_others():
    walking = {"tasks": [{"name": "posture", "type": "joint"}], "walking": {"goal": {}}}
    assert hierarchy(walking) == [{"name": "posture", "type": "joint", "level": 1}]
    standup = {"tasks": [{"name": "spine", "type": "joint"}, {"name": "com", "type": "com"},
                         {"name": "effort", "type": "torque"}]}
    assert [t.get("level", 0) for t in hierarchy(standup)] == [1, 0, 1]
    assert hierarchy({"tasks": [{"name": "posture", "type": "joint"}]}) is None  # one level only
    leveled = {"tasks": [{"name": "a", "type": "com", "level": 0},
                         {"name": "b", "type": "joint", "level": 2}]}
    assert hierarchy(leveled) is None  # the config's own levels are kept


def test_sampling_shares_the_budget_and_spaces_the_steps():
    assert shares([0, 10, 100, 100], 90) == [0, 10, 40, 40]
    assert shares([5, 5], 100) == [5, 5]
    assert shares([7, 50, 50], 60) == [7, 27, 26]
    counts = {step: 2 for step in range(10, 30)}
    chosen = evenly_spaced_steps(counts, 8)
    assert chosen == [10, 16, 23, 29] and sum(counts[s] for s in chosen) <= 8


# --- scoring: success and shifted geometric means ------------------------------------------


def test_the_shifted_geometric_mean_has_its_known_values():
    # √(10 · 40) − 10 = 10
    assert shifted_geometric_mean([0.0, 30.0], 10.0) == pytest.approx(10.0, rel=1e-14)
    assert shifted_geometric_mean([2.0, 2.0, 2.0], 10.0) == pytest.approx(2.0, rel=1e-14)
    assert shifted_geometric_mean([0.0, 0.0]) == 0.0
    # far below the shift it is the arithmetic mean, digits kept (the naive form loses them)
    assert shifted_geometric_mean([1e-12, 3e-12], 10.0) == pytest.approx(2e-12, rel=1e-9)
    assert shifted_geometric_mean([1.0, 100.0], 1.0) == pytest.approx(math.sqrt(2 * 101) - 1)
    with pytest.raises(ValueError):
        shifted_geometric_mean([-1.0, 2.0])
    with pytest.raises(ValueError):
        shifted_geometric_mean([1.0], shift=0.5)


def test_success_needs_a_point_within_every_tolerance_and_the_time_limit():
    good = Outcome(True, 1e-3, 1e-10, 2e-10, 5e-10)
    assert is_success(good, 1e-9)
    assert not is_success(Outcome(True, 1e-3, 1e-9, 0.0, 0.0), 1e-9)  # strict, as qpbenchmark
    assert not is_success(Outcome(True, 1e-3, 0.0, 2e-9, 0.0), 1e-9)
    assert not is_success(Outcome(True, 1e-3, 0.0, 0.0, 2e-9), 1e-9)
    assert not is_success(Outcome(True, 1.1 * TIME_LIMIT, 0.0, 0.0, 0.0), 1e-9)
    assert not is_success(Outcome(False, 1e-3, math.inf, math.inf, math.inf), 1.0)
    assert TOLERANCES == {"default": 1.0, "high_accuracy": 1e-9, "low_accuracy": 1e-3}


def test_summaries_count_failures_at_the_time_limit_and_the_tolerance():
    """Backend a: 2 exact solves of 1 ms. Backend b: one of 3 ms with residuals 1e-6 (a
    failure at 1e-9: inaccurate) and one that found nothing."""
    exact = Outcome(True, 1e-3, 0.0, 0.0, 0.0)
    inaccurate = Outcome(True, 3e-3, 1e-6, 1e-6, 1e-6)
    nothing = Outcome(False, 5e-3, math.inf, math.inf, math.inf, "no solution found")
    floors = (1e-15, 1e-15)
    evaluation = Evaluation(("p0", "p1"), {("high_accuracy", "a"): (exact, exact),
                                           ("high_accuracy", "b"): (inaccurate, nothing)},
                            repeats=1, rounding_levels=floors)
    table = summarize(evaluation, "high_accuracy")
    a, b = table["a"], table["b"]
    assert (a.success_rate, b.success_rate) == (100.0, 0.0)
    assert a.runtime_shm == 1.0
    assert b.runtime_shm == pytest.approx(shifted_geometric_mean([TIME_LIMIT] * 2) / 1e-3)
    # b's residual means: 1e-6 (its own) and 1e-9 (the tolerance, for nothing found)
    expected = shifted_geometric_mean([1e-6, 1e-9]) / 1e-15
    assert b.primal_shm == pytest.approx(expected, rel=1e-9) == b.dual_shm == b.gap_shm
    assert (b.found, b.runtime_median_us, b.primal_median) == (1, pytest.approx(3000.0), 1e-6)
    assert a.runtime_p99_us == pytest.approx(1000.0)


def test_rounding_level_is_machine_epsilon_times_the_data():
    problem = qpsolvers.Problem(np.eye(2), np.array([0.0, -3.0]), np.eye(2), np.array([1.0, 250.0]),
                                lb=np.array([-np.inf, -1e3]))
    assert rounding_level(problem) == pytest.approx(np.finfo(float).eps * 1e3)


@pytest.mark.parametrize("backend", BACKENDS)
def test_every_backend_is_scored_from_its_own_answer(backend, test_set):
    """The residuals of a backend's answer are the KKT formulas evaluated at its x, z."""
    record = test_set.problems[0]
    p = record.problem
    solution, runtime, error = timed_solve(backend_call(backend, "high_accuracy"), p)
    assert error == "", error
    outcome = score(p, solution, runtime)
    if not outcome.found:  # only when it returned no finite x or no multipliers
        assert not (solution.found and solution.x is not None and np.isfinite(solution.x).all()
                    and solution.z is not None)
        return
    x, z = np.asarray(solution.x), np.asarray(solution.z)
    assert outcome.primal == max(0.0, float((p.G @ x - p.h).max()))
    assert outcome.dual == pytest.approx(float(np.abs(p.P @ x + p.q + p.G.T @ z).max()), rel=1e-12)
    assert outcome.gap == pytest.approx(abs(float(x @ p.P @ x + p.q @ x + p.h @ z)), rel=1e-9,
                                        abs=1e-15)


# --- a tiny run, its report, the closed loop, the command ----------------------------------


def test_a_tiny_evaluation_writes_the_report_with_its_tables(test_set, tmp_path):
    solved_in_the_loop = [r for r in test_set.problems if r.reference_backend == "daqp"]
    problems = evenly_spaced(solved_in_the_loop, 3)
    assert len(problems) == 3
    backends = ["daqp", "quadprog"]
    evaluation = evaluate(problems, backends, SETTINGS, repeats=2)
    for setting in SETTINGS:
        for backend in backends:
            outcomes = evaluation.outcomes[setting, backend]
            assert len(outcomes) == 3 and all(o.runtime > 0.0 for o in outcomes)
    # daqp in the loop solved these: in the high-accuracy setting it does so exactly
    assert all(o.found and o.primal < 1e-9 for o in evaluation.outcomes["high_accuracy", "daqp"])
    closed_loop = [ClosedLoopResult("standing", b, 1e-10, True, 0, 300.0, 250.0, 900.0, 0.0, 0,
                                    0.0, 2.4, None) for b in backends]
    plot = plot_runtimes(evaluation, tmp_path / "solvers.png")
    report = write_report(tmp_path / "solvers.md", evaluation, problems,
                          {**test_set.attrs, "file": "set.h5"}, closed_loop, plot,
                          "wbc bench solvers")
    text = report.read_text()
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    header = "| backend | " + " | ".join(SETTING_COLUMNS) + " |"
    for setting, title in zip(SETTINGS, ("Default", "High accuracy", "Low accuracy")):
        section = text.split(f"### {title} settings")[1].split("###")[0]
        assert header in section
        table = summarize(evaluation, setting)
        for backend in backends:
            (row,) = [line for line in section.splitlines() if line.startswith(f"| {backend} |")]
            cells = [cell.strip() for cell in row.strip("|").split("|")]
            assert len(cells) == len(SETTING_COLUMNS) + 1
            assert cells[1] == f"{table[backend].success_rate:.1f}"
            assert cells[6] == f"{table[backend].runtime_median_us:.0f}"
    assert "## Closed loop" in text and closed_loop_table(closed_loop, "standing") in text
    for heading in ("## Method", "## Test set", "## Versions", "| OMP_NUM_THREADS | 1 |",
                    "| qpsolvers |", "| CPU |", "![Runtimes per backend and setting](solvers.png)"):
        assert heading in text


def test_a_replay_of_the_reference_run_reproduces_its_torques(tmp_path):
    """The replay sets the logged states: the reference backend gives its own torques back
    exactly, and any backend is compared at the same states."""
    document = yaml.safe_load((ROOT / "configs" / "walking.yaml").read_text())
    document["duration"] = 0.25
    config = tmp_path / "walking.yaml"
    config.write_text(yaml.safe_dump(document))
    results = run_closed_loop(config, ["daqp", "quadprog"])
    daqp, quadprog = results
    assert daqp.backend == "daqp" and daqp.replay_torque_error == 0.0
    assert daqp.closed_loop_torque_error == 0.0 and daqp.replay_failures == 0
    # quadprog solves the same QPs exactly: same torques up to rounding amplified by M⁻¹
    assert quadprog.replay_torque_error <= 1e-6 * quadprog.reference_peak_torque
    assert quadprog.reference_peak_torque > 1.0  # [N·m] a robot carrying its weight
    assert quadprog.step_median_us > 0.0 and quadprog.qp_failures == 0


def test_wbc_bench_without_a_source_checkout_says_so(monkeypatch, capsys):
    from wbc.exceptions import ResourceNotFound
    from wbc.model import resources

    def missing(kind: str):
        raise ResourceNotFound(f"bundled folder {kind!r} not found")

    monkeypatch.setattr(resources, "data_dir", missing)
    assert main(["bench", "solvers"]) == 2
    assert "source checkout" in capsys.readouterr().err


def test_wbc_bench_runs_the_script_next_to_the_package(monkeypatch):
    import subprocess

    calls = []
    monkeypatch.setattr(subprocess, "call", lambda command: calls.append(command) or 0)
    assert main(["bench", "solvers", "--settings", "default", "--backends", "daqp", "osqp",
                 "--out", "somewhere", "--skip-closed-loop"]) == 0
    (command,) = calls
    assert command[1] == str(ROOT / "benchmarks" / "solvers" / "run.py")
    assert command[2:] == ["--skip-closed-loop", "--settings", "default", "--backends", "daqp",
                           "osqp", "--out", "somewhere"]
