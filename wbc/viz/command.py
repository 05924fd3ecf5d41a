"""``wbc view RUN_DIR_OR_LOG``: replay a run log in the 3D web view until interrupted."""

from __future__ import annotations

import argparse
from pathlib import Path

from wbc.exceptions import ConfigError


def log_path(run_dir_or_log: str | Path) -> Path:
    """The ``log.h5`` of a run folder, or the log file itself."""
    path = Path(run_dir_or_log)
    if path.is_dir():
        path = path / "log.h5"
    if not path.is_file():
        raise ConfigError(f"no run log at {str(path)!r} (give a run folder or its log.h5)")
    return path


def view(args: argparse.Namespace) -> int:
    """Serve the replay of ``args.log``; playback starts when the first browser connects."""
    from wbc.viz.hdf5_source import Hdf5LogSource
    from wbc.viz.panels import read_metrics
    from wbc.viz.replay_clock import check_speed
    from wbc.viz.viewer import Viewer

    speed = check_speed(args.speed)
    path = log_path(args.log)
    source = Hdf5LogSource(path)
    viewer = Viewer(source, port=args.port, speed=speed, metrics=read_metrics(path))
    started = []

    @viewer.server.on_client_connect
    def _(client) -> None:
        if not started:
            started.append(client)
            viewer.play()

    span = f"{source.rows} rows, {source.timeline[-1]:g} s"
    print(f"wbc view: {path} ({span}) at {viewer.url}", flush=True)
    if not args.no_browser_hint:
        print("  open that address in a web browser; Ctrl-C stops the server", flush=True)
    try:
        viewer.run()
    except KeyboardInterrupt:
        pass
    finally:
        viewer.close()
    return 0


def add_command(commands: argparse._SubParsersAction) -> None:
    """Register ``view RUN_DIR_OR_LOG [--port N] [--speed S] [--no-browser-hint]``."""
    parser = commands.add_parser("view", help="replay a run log in a 3D web view (viser)")
    parser.add_argument("log", metavar="RUN_DIR_OR_LOG",
                        help="run folder (holding log.h5) or a log file")
    parser.add_argument("--port", type=int, default=8080,
                        help="port of the web server (default 8080)")
    parser.add_argument("--speed", type=float, default=1.0,
                        help="replay speed (default 1: real time)")
    parser.add_argument("--no-browser-hint", action="store_true",
                        help="print only the address, not how to open it")
    parser.set_defaults(handler=view)

