"""``natmotion view``: the hands-on viewer in the browser (needs the extra ``natmotion[view]``).

    natmotion view [--robot NAME | --urdf PATH [--base LINK] [--tip LINK]] [--q "q1,...,qn"]
                   [--strategy active|fixed_posture|elbow_up|damped] [--host 127.0.0.1] [--port P]
                   [--no-browser] [--replay PATH [--row N]] [--seconds S] [--screenshot PNG]

This module imports neither viser nor the server: the command line checks for the extra first
(cli.COMMANDS).
"""

from __future__ import annotations

import argparse
import sys
import time
import webbrowser
from pathlib import Path

from .._cli_common import CliError, add_robot_arguments, load_robot, parse_vector
from ..controllers import STRATEGIES

DESCRIPTION = (
    "A viser page with the arm, its mass ellipsoid and friction forces at the tool, and a gizmo on the tool "
    "that is the surgeon's hand: the real 1 ms step runs at real time against it. --replay shows a trial "
    "CSV (re-simulated) or one row of a study's trials.csv side by side. Needs the extra: "
    "pip install 'natmotion[view]'."
)


def setup(parser: argparse.ArgumentParser):
    parser.description = DESCRIPTION
    _configure(parser)
    return _run


def _configure(parser: argparse.ArgumentParser) -> None:
    add_robot_arguments(parser, required=False)
    parser.add_argument(
        "--q",
        metavar='"q1,...,qn"',
        help="start configuration in rad (default: the trials' nominal posture for 7 joints)",
    )
    parser.add_argument(
        "--strategy",
        choices=STRATEGIES,
        default="active",
        help="redundancy strategy of the step (default active; changeable in the page)",
    )
    parser.add_argument(
        "--host", default="127.0.0.1", help="address to serve on (default 127.0.0.1: this machine only)"
    )
    parser.add_argument("--port", type=int, help="TCP port (default: a free one, printed)")
    parser.add_argument("--no-browser", action="store_true", help="do not open a browser")
    parser.add_argument("--replay", metavar="PATH", help="show a trial CSV or a study's trials.csv instead")
    parser.add_argument("--row", type=int, default=0, help="with --replay of a study: the row, from 0 (default 0)")
    parser.add_argument("--seconds", type=float, help="stop after this many seconds (default: run until Ctrl-C)")
    parser.add_argument(
        "--screenshot", metavar="PNG", help="write a headless-Chromium screenshot of the page to PNG, then stop"
    )


def _run(args: argparse.Namespace) -> int:
    if args.port is not None and not 0 < args.port < 65536:
        raise CliError(f"--port: must be in 1..65535, got {args.port}")
    if args.seconds is not None and not args.seconds > 0:
        raise CliError(f"--seconds: must be > 0, got {args.seconds}")
    if args.robot is None and args.urdf is None:
        args.robot = "lwr4plus"
    load_robot(args)  # bad robot options fail here, before a server starts

    def new_robot():
        return load_robot(args)

    if args.replay is not None:
        from .replay import ReplayViewer

        path = Path(args.replay)
        if not path.is_file():
            raise CliError(f"--replay: no such file: '{path}'")
        viewer = ReplayViewer(
            new_robot, path, row=args.row, host=args.host, port=args.port, progress=lambda text: print(text, flush=True)
        )
    else:
        from .server import HandsOnViewer

        q0 = None if args.q is None else parse_vector(args.q, "--q")
        viewer = HandsOnViewer(new_robot, strategy=args.strategy, q0=q0, host=args.host, port=args.port)
    with viewer:
        print(f"natmotion view: serving {viewer.url} (Ctrl-C to stop)", flush=True)
        if args.screenshot is not None:
            from .screenshot import capture

            # ready when the browser's client is connected (it then gets the whole scene)
            print(f"screenshot: {capture(viewer.url, args.screenshot, ready=viewer.server.get_clients)}")
            return 0
        if not args.no_browser:
            webbrowser.open(viewer.url)
        try:
            deadline = None if args.seconds is None else time.monotonic() + args.seconds
            while deadline is None or time.monotonic() < deadline:
                time.sleep(0.2)
        except KeyboardInterrupt:
            print("", file=sys.stderr)
    return 0
