"""The ``humanoid-nbv`` console command."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

import numpy as np

from . import __version__, _core


class CliError(Exception):
    """A user error on the command line: printed on one line, exit code 2."""


def _cmd_demo(args: argparse.Namespace) -> int:
    pose = _core.core.CameraPose([args.x, args.y, args.z], [0.0, args.pitch, args.yaw])
    np.set_printoptions(precision=4, suppress=True)
    print(f"humanoid_nbv {__version__}: stages {', '.join(_stages())}")
    print(pose)
    print("view direction (world):", pose.view_direction())
    print("head-to-world transform:\n", pose.matrix())
    return 0


def _stages() -> list[str]:
    return [n for n in dir(_core) if type(getattr(_core, n)).__name__ == "module"]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="humanoid-nbv",
        description="Autonomous visual modeling of an object by a humanoid robot "
        "(Foissotte et al., ICIA 2009).",
    )
    parser.add_argument("--version", action="version", version=f"humanoid_nbv {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    demo = sub.add_parser("demo", help="show what the engine computes for one camera pose")
    demo.add_argument("--x", type=float, default=-4.0, help="camera x, m (default -4)")
    demo.add_argument("--y", type=float, default=0.0, help="camera y, m (default 0)")
    demo.add_argument("--z", type=float, default=1.3, help="camera height, m (default 1.3)")
    demo.add_argument("--pitch", type=float, default=0.1, help="pitch, rad, positive looks down")
    demo.add_argument("--yaw", type=float, default=0.0, help="yaw, rad")
    demo.set_defaults(func=_cmd_demo)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except (CliError, ValueError, OSError) as error:
        print(f"humanoid-nbv: error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
