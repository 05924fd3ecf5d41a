"""The ``wbc`` command."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence

# Pinocchio's OpenMP threads make one small control step 30× slower on 2 cores.
os.environ.setdefault("OMP_NUM_THREADS", "1")


def _info(args: argparse.Namespace) -> int:
    from wbc.model import RobotModel, icub_urdf
    from wbc.model.icub import EXTRA_FRAMES, root_on_floor

    path = args.urdf or icub_urdf()
    robot = RobotModel.from_urdf(path)
    q = robot.configuration(root=root_on_floor()) if args.urdf is None else robot.neutral()
    robot.update(q, [0.0] * robot.nv)
    frames = [f for f in EXTRA_FRAMES if robot.has_frame(f)]
    print(f"{path}")
    print(robot.summary(frames))
    return 0


def build_parser() -> argparse.ArgumentParser:
    from wbc import __version__

    parser = argparse.ArgumentParser(prog="wbc", description="Whole-body dynamic control by LQP.")
    parser.add_argument("--version", action="version", version=f"wbc {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")
    info = commands.add_parser("info", help="load a robot model and print its summary")
    info.add_argument("urdf", nargs="?", help="URDF file (default: the bundled iCub, soles on z = 0)")
    info.set_defaults(handler=_info)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 0
    from wbc.exceptions import WbcError

    try:
        return args.handler(args)
    except WbcError as exc:
        print(f"wbc: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
