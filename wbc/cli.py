"""The ``wbc`` command."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from pathlib import Path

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


def bundled_configs() -> dict[str, Path]:
    """{name: path} of the experiment files shipped with the package."""
    from wbc.model.resources import data_dir

    return {path.stem: path for path in sorted(data_dir("configs").glob("*.yaml"))}


def resolve_config(name: str) -> Path:
    """A config path, or the name of a bundled config (``walking`` or ``walking.yaml``)."""
    from wbc.exceptions import ConfigError

    path = Path(name)
    if path.is_file():
        return path
    bundled = bundled_configs()
    stem = path.stem if path.suffix in (".yaml", ".yml") else path.name
    if stem in bundled and path.parent == Path("."):
        return bundled[stem]
    raise ConfigError(f"no experiment file {name!r} (bundled: {', '.join(bundled)})")


def _overrides(args: argparse.Namespace) -> dict:
    import yaml

    from wbc.exceptions import ConfigError

    overrides = {}
    for item in args.set or ():
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise ConfigError(f"--set expects KEY=VALUE, got {item!r}")
        parsed = yaml.safe_load(value)
        if isinstance(parsed, str):  # YAML 1.1 reads 1e-10 (no dot) as a string
            try:
                parsed = float(parsed)
            except ValueError:
                pass
        overrides[key] = parsed
    if getattr(args, "duration", None) is not None:
        overrides["duration"] = args.duration
    if getattr(args, "backend", None) is not None:
        overrides["controller.backend"] = args.backend
    return overrides


def _progress_bar(width: int = 40):
    state = {"last": -1}

    def show(step: int, steps: int) -> None:
        filled = step * width // steps
        if filled != state["last"] or step == steps:
            state["last"] = filled
            bar = "█" * filled + "·" * (width - filled)
            sys.stderr.write(f"\r  [{bar}] {100 * step // steps:3d} %")
            if step == steps:
                sys.stderr.write("\n")
            sys.stderr.flush()
    return show


def _run(args: argparse.Namespace) -> int:
    from wbc.scenarios import Experiment

    path = resolve_config(args.config)
    experiment = Experiment.from_file(path, _overrides(args))
    config = experiment.config
    out = Path(args.out) if args.out else Path("runs") / config.name
    viewers = []
    if args.view:
        from wbc.viz import LiveViewer

        def live_view(logger):
            viewers.append(LiveViewer(logger, port=args.port))
            print(f"  3D view: {viewers[-1].url}", flush=True)
            return viewers[-1]
    if not args.quiet:
        print(f"{config.name}: {config.description}".rstrip(": "))
        print(f"  {config.duration:g} s at dt = {config.dt:g} s, {config.controller.strategy} "
              f"{config.controller.formalism} LQP on {config.controller.backend}; output {out}/")
    result = experiment.run(out, progress=None if args.quiet else _progress_bar(),
                            viewers=[live_view] if args.view else (), plots=not args.no_plots)
    if not args.quiet:
        metrics = result.metrics
        print(f"  {metrics['steps']} steps, {metrics['qp_failures']} failed QPs, control step "
              f"{1e6 * metrics['control_step_median']:.0f} µs median, "
              f"{metrics['real_time_factor']:.1f}× real time")
        for name, check in result.checks.items():
            bounds = " ".join(f"{k} {check[k]:g}" for k in ("min", "max") if check[k] is not None)
            verdict = "ok  " if check["passed"] else "FAIL"
            value = check["value"]
            shown = f"{value:.4g}" if isinstance(value, int | float) else str(value)
            print(f"  {verdict} {name} = {shown} ({bounds})")
        if result.error:
            print(f"  error: {result.error}")
        print(f"  {'passed' if result.passed else 'FAILED'}: {out / 'metrics.json'}")
    if viewers:
        print(f"  the run is over; serving the 3D view at {viewers[0].url} until Ctrl-C", flush=True)
        viewers[0].serve_forever()
    return 0 if result.passed else 1


def _list(args: argparse.Namespace) -> int:
    from wbc.config import load_config

    for name, path in bundled_configs().items():
        description = load_config(path).description
        print(f"{name:28s} {description}")
    return 0


def _check(args: argparse.Namespace) -> int:
    from wbc.config import load_config
    from wbc.scenarios import build_model, check_names

    for name in args.configs:
        path = resolve_config(name)
        config = load_config(path)
        check_names(config, build_model(config, path.parent), str(path))
        print(f"ok: {path}")
    return 0


def _bench(args: argparse.Namespace) -> int:
    import subprocess

    from wbc.exceptions import ResourceNotFound
    from wbc.model.resources import data_dir

    try:
        script = data_dir("benchmarks") / args.name / "run.py"
    except ResourceNotFound:
        script = None
    if script is None or not script.is_file():
        raise ResourceNotFound(f"wbc bench runs benchmarks/{args.name}/run.py of a source "
                               f"checkout, not found next to the wbc package: clone the "
                               f"repository and install it with `pip install -e .`")
    forwarded = ["--record"] * args.record + ["--skip-closed-loop"] * args.skip_closed_loop
    for option in ("settings", "backends"):
        forwarded += [f"--{option}", *getattr(args, option)] if getattr(args, option) else []
    forwarded += ["--out", args.out] if args.out else []
    return subprocess.call([sys.executable, str(script), *forwarded])


def build_parser() -> argparse.ArgumentParser:
    from wbc import __version__

    parser = argparse.ArgumentParser(prog="wbc", description="Whole-body dynamic control by LQP.")
    parser.add_argument("--version", action="version", version=f"wbc {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")
    info = commands.add_parser("info", help="load a robot model and print its summary")
    info.add_argument("urdf", nargs="?", help="URDF file (default: the bundled iCub, soles on z = 0)")
    info.set_defaults(handler=_info)

    run = commands.add_parser("run", help="run an experiment file and write its log, metrics, plots")
    run.add_argument("config", help="experiment file, or the name of a bundled one (wbc list)")
    run.add_argument("--duration", type=float, help="simulated time [s] (overrides the file's)")
    run.add_argument("--backend", help="QP backend (overrides controller.backend)")
    run.add_argument("--out", help="output folder (default: runs/<experiment name>)")
    run.add_argument("--set", action="append", metavar="KEY=VALUE",
                     help="override a key of the file, e.g. --set controller.formalism=action")
    run.add_argument("--quiet", action="store_true", help="no progress bar, no summary")
    run.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    run.add_argument("--view", action="store_true", help="show the run live in a 3D web view")
    run.add_argument("--port", type=int, default=8080, help="port of the 3D web view")
    run.set_defaults(handler=_run)

    listing = commands.add_parser("list", help="list the bundled experiment files")
    listing.set_defaults(handler=_list)

    check = commands.add_parser("check", help="validate experiment files without running them")
    check.add_argument("configs", nargs="+", help="experiment files or bundled names")
    check.set_defaults(handler=_check)

    bench = commands.add_parser("bench", help="run a benchmark of a source checkout (benchmarks/)")
    bench.add_argument("name", choices=["solvers"], help="solvers: the QP backends compared")
    bench.add_argument("--record", action="store_true", help="record the QP test set again first")
    bench.add_argument("--settings", nargs="+", help="default high_accuracy low_accuracy (all)")
    bench.add_argument("--backends", nargs="+", help="QP backends (default: every installed one)")
    bench.add_argument("--out", help="folder of solvers.md and solvers.png (benchmarks/results)")
    bench.add_argument("--skip-closed-loop", action="store_true", help="only the recorded QPs")
    bench.set_defaults(handler=_bench)
    from wbc.viz.command import add_command as add_view_command
    add_view_command(commands)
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
