"""Time one LQP control step of the standing iCub, per QP backend and per case.

Not a test. Cases (eight closed foot contacts, four per sole, μ = 1.5, dt = 1 ms):

- ``posture``: a posture JointTask on the 32 joints (Kp = 10, thesis appendix B.2.1);
- ``com_posture``: a CoM task (Kp = 20, weight 1) and the posture task (weight 0.1),
  the standing variant "on two feet with a CoM task and a posture task";
- ``pinned``: the posture task, stiff (Kp = 400) towards a far posture, μ = 0.1 with
  four-facet cones and |τ| ≤ 15 N·m, on the states of ``posture``: friction and torque
  rows bind at every step, so that every step calls the backend (in the other cases the
  unconstrained optimum is feasible and none is called: see the ``qp`` column).

The states come from a simulation of the standing iCub controlled by the case's own
controller; each backend's controller then runs on the same states, warm-started from
step to step. Printed per backend and case: median and p99 of the whole
``LQPController.update`` call (wall clock), its median CPU time (the process's own,
steadier than the wall clock on a shared machine), the median of each part — model update (one
computeAllTerms), tasks and constraints (every matrix, the formalism's map), solve (the
strategy and its QP backend), other (the rest of ``update``) — the QP size and the
failures, with the machine and ``OMP_NUM_THREADS``. ``--closed-loop`` adds the
simulator step + control step of the standing iCub at dt = 0.01 s.

Run: ``OMP_NUM_THREADS=1 python benchmarks/control_step.py [--backend daqp] [--case posture]
[--steps 300] [--json OUT]``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")  # before Pinocchio's OpenMP runtime starts

import argparse  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import time  # noqa: E402
import warnings  # noqa: E402

import numpy as np  # noqa: E402

from wbc.lqp import LQPController, PointContact  # noqa: E402
from wbc.model import RobotModel  # noqa: E402
from wbc.model.icub import FOOT_CONTACTS, root_on_floor  # noqa: E402
from wbc.sim import (  # noqa: E402
    PerfMonitor,
    Plane,
    Point,
    TorqueController,
    WeightController,
    World,
    simulate,
)
from wbc.solvers import SolverSettings, available_backends  # noqa: E402
from wbc.solvers.two_stage import UNCONSTRAINED_OPTIMUM  # noqa: E402
from wbc.tasks import CoMTask, JointTask  # noqa: E402

FOOT_POINTS = (*FOOT_CONTACTS["l_sole"], *FOOT_CONTACTS["r_sole"])
STANDING_JOINTS = {"l_shoulder_roll": 0.4, "r_shoulder_roll": 0.4, "l_elbow": 0.5, "r_elbow": 0.5}
CASES: tuple[str, ...] = ("posture", "com_posture", "pinned")
#: The far posture of the ``pinned`` case [rad].
PINNED_JOINTS = {"torso_pitch": 0.6, "torso_roll": 0.3, "l_elbow": 1.2, "r_shoulder_pitch": -1.0,
                 "l_hip_roll": 0.3}
PARTS: tuple[str, ...] = ("update", "build", "solve", "other")
CONTROL_PERIOD = 1e-3  # [s]


def case_tasks(model: RobotModel, case: str) -> list:
    """The tasks of ``case`` (module docstring)."""
    if case == "posture":
        return [JointTask("posture", kp=10.0)]
    if case == "com_posture":
        return [CoMTask("com", kp=20.0, weight=1.0), JointTask("posture", kp=10.0, weight=0.1)]
    if case == "pinned":
        goal = model.configuration(joints={**STANDING_JOINTS, **PINNED_JOINTS},
                                   root=root_on_floor())
        return [JointTask("posture", kp=400.0, target=goal[7:])]
    raise ValueError(f"case must be one of {CASES}, got {case!r}")


def controller_for(model: RobotModel, backend: str, case: str = "posture", formalism: str = "full",
                   strategy: str = "weighted", dt: float = CONTROL_PERIOD) -> LQPController:
    pinned = case == "pinned"
    contacts = [PointContact(name, name, mu=0.1 if pinned else 1.5, npan=4 if pinned else 8)
                for name in FOOT_POINTS]
    return LQPController(model, case_tasks(model, case), contacts, formalism=formalism,
                         strategy=strategy, settings=SolverSettings(backend=backend), dt=dt,
                         torque_limits=15.0 if pinned else None)


def standing_world(model: RobotModel, controller: LQPController) -> World:
    """The iCub on the floor (eight point contacts, μ = 1.5), gravity and ``controller``."""
    q0 = model.configuration(joints=STANDING_JOINTS, root=root_on_floor())
    world = World(model, q=q0)
    world.add_controller(WeightController())
    world.add_controller(TorqueController(controller))
    floor = Plane("floor", "universe")
    for name in FOOT_POINTS:
        world.add_contact(Point(name, name), floor, mu=1.5, name=name)
    return world


def standing_states(steps: int, case: str = "posture", dt: float = CONTROL_PERIOD,
                    backend: str | None = None) -> list[tuple[np.ndarray, np.ndarray, float]]:
    """(q, v, t) of ``steps`` simulation steps of the standing iCub under ``case``'s controller."""
    model = RobotModel.icub()
    backend = backend or available_backends()[0]
    world = standing_world(model, controller_for(model, backend, case, dt=dt))
    states = []
    for _ in range(steps):
        states.append((world.q, world.v, world.t))
        world.step(dt)
    return states


def called_backend(solution) -> bool:
    """Whether some QP of the step went to the backend (not met by its unconstrained optimum)."""
    if solution.qp is None:
        return False
    return any(UNCONSTRAINED_OPTIMUM not in level.status and "determined by" not in level.status
               for level in solution.qp.levels)


def time_controller(controller: LQPController, states) -> dict:
    """Per-step times [s] of ``controller.update`` on ``states`` and of its parts."""
    samples = {part: [] for part in (*PARTS, "step", "cpu", "backend")}
    clock, cpu_clock = time.perf_counter, time.process_time
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # failures are counted
        for q, v, t in states:
            cpu_start = cpu_clock()
            start = clock()
            controller.update(q, v, t)
            step = clock() - start
            samples["cpu"].append(cpu_clock() - cpu_start)
            solution = controller.solution
            samples["update"].append(solution.update_time)
            samples["build"].append(solution.build_time)
            samples["solve"].append(solution.solve_time)
            samples["other"].append(step - solution.step_time)
            samples["step"].append(step)
            samples["backend"].append(called_backend(solution))
    return {part: np.asarray(values) for part, values in samples.items()}


def measure(backend: str, case: str, states, formalism: str = "full",
            strategy: str = "weighted") -> dict:
    """Median and p99 step time [µs], median parts [µs], QP size and failures of one run."""
    controller = controller_for(RobotModel.icub(), backend, case, formalism, strategy)
    samples = time_controller(controller, states)
    solution = controller.solution
    return {
        "backend": backend, "case": case, "formalism": formalism, "strategy": strategy,
        "steps": len(states),
        "median_us": 1e6 * float(np.median(samples["step"])),
        "p99_us": 1e6 * float(np.percentile(samples["step"], 99)),
        "cpu_median_us": 1e6 * float(np.median(samples["cpu"])),
        "parts_median_us": {part: 1e6 * float(np.median(samples[part])) for part in PARTS},
        "n_variables": solution.n_variables, "n_equalities": solution.n_equalities,
        "n_inequalities": solution.n_inequalities, "failures": controller.failure_count,
        "backend_calls": int(np.sum(samples["backend"])),
    }


def closed_loop(backend: str, steps: int, dt: float = 0.01) -> dict:
    """Median simulator + control step [µs] of the standing iCub at ``dt``, real-time factor."""
    model = RobotModel.icub()
    world = standing_world(model, controller_for(model, backend, "posture", dt=dt))
    perf = PerfMonitor()  # the controller's dt: joint-limit prediction of one period
    simulate(world, np.arange(steps + 1) * dt, [perf])
    stats = perf.statistics()
    step = stats["step"]["median"]
    return {"backend": backend, "dt": dt, "steps": steps, "step_median_us": 1e6 * step,
            "controllers_median_us": 1e6 * stats["controllers"]["median"],
            "real_time_factor": dt / step}


def machine() -> dict:
    return {"platform": platform.platform(), "processor": platform.processor(),
            "machine": platform.machine(), "python": platform.python_version(),
            "cpu_count": os.cpu_count(), "omp_num_threads": os.environ.get("OMP_NUM_THREADS")}


def run(backends, cases, steps: int, formalism: str = "full", strategy: str = "weighted") -> dict:
    """The measurement of every backend on every case (states simulated once per case)."""
    results = []
    simulated = {}
    for case in cases:
        simulated_case = "posture" if case == "pinned" else case  # replayed, not simulated
        if simulated_case not in simulated:
            simulated[simulated_case] = standing_states(steps, simulated_case)
        states = simulated[simulated_case]
        for backend in backends:
            results.append(measure(backend, case, states, formalism, strategy))
    return {"machine": machine(), "control_period": CONTROL_PERIOD, "results": results}


def print_report(report: dict) -> None:
    info = report["machine"]
    print(f"{info['platform']}, {info['cpu_count']} CPUs, "
          f"OMP_NUM_THREADS={info['omp_num_threads']}, "
          f"control period {report['control_period'] * 1e3:g} ms")
    print(f"{'case':<12} {'backend':<9} {'median':>7} {'p99':>7} {'cpu':>6} | {'update':>6} "
          f"{'build':>6} {'solve':>6} {'other':>6} | {'n':>3} {'n_eq':>4} {'n_in':>4} {'fail':>4}"
          f" {'qp':>4}   [µs; qp: steps that called the backend]")
    for r in report["results"]:
        parts = r["parts_median_us"]
        print(f"{r['case']:<12} {r['backend']:<9} {r['median_us']:7.0f} {r['p99_us']:7.0f} "
              f"{r['cpu_median_us']:6.0f} | "
              f"{parts['update']:6.0f} {parts['build']:6.0f} {parts['solve']:6.0f} "
              f"{parts['other']:6.0f} | {r['n_variables']:3d} {r['n_equalities']:4d} "
              f"{r['n_inequalities']:4d} {r['failures']:4d} {r['backend_calls']:4d}")
    for r in report.get("closed_loop", ()):
        print(f"closed loop, {r['backend']}, dt = {r['dt']} s: simulation + control "
              f"{r['step_median_us']:.0f} µs per step "
              f"(control {r['controllers_median_us']:.0f} µs), "
              f"{r['real_time_factor']:.1f}× real time")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--backend", action="append", choices=available_backends(),
                        help="backend to time (repeatable; default: every installed one)")
    parser.add_argument("--case", action="append", choices=CASES,
                        help="case to time (repeatable; default: all)")
    parser.add_argument("--steps", type=int, default=300,
                        help="control steps per run (default 300)")
    parser.add_argument("--formalism", choices=("full", "action"), default="full")
    parser.add_argument("--strategy", choices=("weighted", "hierarchical"), default="weighted")
    parser.add_argument("--closed-loop", action="store_true",
                        help="also time simulation + control at dt = 0.01 s")
    parser.add_argument("--json", metavar="OUT", help="write the results as JSON to OUT")
    args = parser.parse_args()
    backends = args.backend or available_backends()
    report = run(backends, args.case or CASES, args.steps, args.formalism, args.strategy)
    if args.closed_loop:
        report["closed_loop"] = [closed_loop(backend, args.steps) for backend in backends]
    print_report(report)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as out:
            json.dump(report, out, indent=2)


if __name__ == "__main__":
    main()
