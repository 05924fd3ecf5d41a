"""Time one LQP control step of the standing iCub on every installed QP backend.

Not a test. The states come from a 1 s simulation of the standing iCub (thesis
appendix B.2.1: posture task, Kp = 10, eight closed foot contacts); each backend's
controller then runs on the same states, warm-started from step to step, and the
median time of its three parts is printed: model update (one computeAllTerms), task
and constraint build (matrices of every task and constraint, formalism map), and solve
(the QP backend, through the strategy), with the size of the QP.

Run: ``OMP_NUM_THREADS=1 python benchmarks/control_step.py [--formalism action] [--steps 100]``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")  # before Pinocchio's OpenMP runtime starts

import argparse  # noqa: E402
import warnings  # noqa: E402

import numpy as np  # noqa: E402

from wbc.lqp import LQPController, PointContact  # noqa: E402
from wbc.model import RobotModel  # noqa: E402
from wbc.model.icub import FOOT_CONTACTS, root_on_floor  # noqa: E402
from wbc.sim import Plane, Point, TorqueController, WeightController, World  # noqa: E402
from wbc.solvers import SolverSettings, available_backends  # noqa: E402
from wbc.tasks import JointTask  # noqa: E402

FOOT_POINTS = (*FOOT_CONTACTS["l_sole"], *FOOT_CONTACTS["r_sole"])
STANDING_JOINTS = {"l_shoulder_roll": 0.4, "r_shoulder_roll": 0.4, "l_elbow": 0.5, "r_elbow": 0.5}


def controller_for(model: RobotModel, backend: str, formalism: str, strategy: str) -> LQPController:
    contacts = [PointContact(name, name, mu=1.5) for name in FOOT_POINTS]
    return LQPController(model, [JointTask("posture", kp=10.0)], contacts, formalism=formalism,
                         strategy=strategy, settings=SolverSettings(backend=backend))


def standing_states(steps: int, dt: float = 0.01) -> list[tuple[np.ndarray, np.ndarray, float]]:
    """States of the standing iCub simulated with the fastest backend."""
    model = RobotModel.icub()
    q0 = model.configuration(joints=STANDING_JOINTS, root=root_on_floor())
    world = World(model, q=q0)
    world.add_controller(WeightController())
    world.add_controller(TorqueController(controller_for(model, "daqp", "full", "weighted")))
    floor = Plane("floor", "universe")
    for name in FOOT_POINTS:
        world.add_contact(Point(name, name), floor, mu=1.5, name=name)
    states = []
    for _ in range(steps):
        states.append((world.q, world.v, world.t))
        world.step(dt)
    return states


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=100, help="control steps timed per backend")
    parser.add_argument("--formalism", choices=("full", "action"), default="full")
    parser.add_argument("--strategy", choices=("weighted", "hierarchical"), default="weighted")
    args = parser.parse_args()
    states = standing_states(args.steps)
    print(f"standing iCub, {args.formalism} formalism, {args.strategy} strategy, {args.steps} steps, "
          f"OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS')}")
    print(f"{'backend':<10} {'update':>9} {'build':>9} {'solve':>9} {'step':>9}   "
          f"{'n':>4} {'n_eq':>5} {'n_ineq':>6}  failures   (median times, ms)")
    for backend in available_backends():
        model = RobotModel.icub()
        controller = controller_for(model, backend, args.formalism, args.strategy)
        parts = {"update": [], "build": [], "solve": []}
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # failures are counted below
            for q, v, t in states:
                controller.update(q, v, t)
                solution = controller.solution
                parts["update"].append(solution.update_time)
                parts["build"].append(solution.build_time)
                parts["solve"].append(solution.solve_time)
        medians = {k: 1e3 * float(np.median(v)) for k, v in parts.items()}
        total = 1e3 * float(np.median(np.sum([parts[k] for k in parts], axis=0)))
        print(f"{backend:<10} {medians['update']:9.3f} {medians['build']:9.3f} {medians['solve']:9.3f} "
              f"{total:9.3f}   {solution.n_variables:4d} {solution.n_equalities:5d} "
              f"{solution.n_inequalities:6d}  {controller.failure_count:8d}")


if __name__ == "__main__":
    main()
