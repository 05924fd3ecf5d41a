"""Time one simulation step of the iCub standing on the floor on its eight foot contacts.

Run: ``OMP_NUM_THREADS=1 python benchmarks/sim_step.py [--steps N] [--dt DT]``.
The robot holds its initial pose with a joint PD controller (plus gravity as a
controller); every foot corner is a point contact with the floor plane, so eight
contacts are active at every step. Prints the median time per step and per part
[µs] and the Gauss-Seidel iterations per step.
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")  # before Pinocchio's OpenMP runtime starts

import numpy as np  # noqa: E402

from wbc.model import RobotModel  # noqa: E402
from wbc.model.icub import FOOT_CONTACTS, root_on_floor  # noqa: E402
from wbc.sim import (  # noqa: E402
    JointPDController,
    PerfMonitor,
    Plane,
    Point,
    WeightController,
    World,
    simulate,
)


def icub_on_floor(torsion_radius: float) -> tuple[World, list]:
    """The iCub, soles on z = 0, holding its pose, with eight foot contacts."""
    robot = RobotModel.icub()
    q = robot.configuration(root=root_on_floor())  # neutral pose: the CoM is over the feet
    world = World(robot, q)
    world.add_controller(WeightController())
    joints = robot.actuated_joint_names
    targets = {name: q[robot.q_slice(name)][0] for name in joints}
    world.add_controller(JointPDController(joints, kp=200.0, kd=10.0, q_des=targets))
    floor = Plane("floor", "universe")
    contacts = [
        world.add_contact(Point(frame, frame), floor, mu=1.0, torsion_radius=torsion_radius)
        for frame in FOOT_CONTACTS["l_sole"] + FOOT_CONTACTS["r_sole"]
    ]
    return world, contacts


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=500)
    parser.add_argument("--dt", type=float, default=0.01)
    args = parser.parse_args()
    print(f"OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS')}; iCub, 8 foot point contacts, "
          f"dt = {args.dt} s, {args.steps} steps (median over the steps)")
    for torsion_radius in (0.0, 0.01):
        world, contacts = icub_on_floor(torsion_radius)
        perf = PerfMonitor()
        simulate(world, np.arange(args.steps + 1) * args.dt, [perf])
        active = sum(c.is_active() for c in contacts)
        stats = perf.statistics()
        print(f"\ntorsion radius {torsion_radius} m ({contacts[0].rows} rows per contact), "
              f"{active} active contacts at the end")
        print(f"  step: {stats['step']['median'] * 1e6:.0f} µs median "
              f"({stats['step']['mean'] * 1e6:.0f} µs mean); Gauss-Seidel iterations per step: "
              f"median {np.median(perf.iterations):.0f}, max {max(perf.iterations)}")
        for part in ("model_update", "controllers", "constraints", "integration"):
            print(f"  {part:<13} {stats[part]['median'] * 1e6:8.0f} µs")


if __name__ == "__main__":
    main()
