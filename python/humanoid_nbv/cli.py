"""The ``humanoid-nbv`` console command."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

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


def _cmd_model(args: argparse.Namespace) -> int:
    from . import config as run_config
    from . import modeling
    from .runner import _isolate_gl

    # The preset first, then the parameter file's keys over it (section by section).
    params = run_config.load_preset(args.preset) if args.preset else {}
    if args.params:
        params = run_config.merge_parameters(params, run_config.load_parameter_file(args.params))
    if args.max_views is not None and args.max_views < 1:
        raise CliError(f"--max-views must be >= 1, got {args.max_views}")
    config = run_config.config_from_parameters(
        params,
        scene=args.scene,
        robot_urdf=args.robot,
        robot_source=str(Path(args.params)) if args.params and params.get("robot") else None,
        camera_frame=args.camera_frame,
        left_sole=args.left_sole,
        right_sole=args.right_sole,
        seed=args.seed,
        pictures=not args.no_pictures,
        scale=args.scale,
        up_axis=args.up_axis,
    )
    if args.resolution is not None:
        config.modeling["resolution"] = _resolution(args.resolution)
    if args.max_views is not None:
        config.modeling["max_views"] = args.max_views
    if args.backend is not None:
        config.modeling["backend"] = args.backend
    if args.workers is not None:
        if args.workers < 0:
            raise CliError(f"--workers must be >= 0 (0: one per core), got {args.workers}")
        config.modeling["workers"] = args.workers
    out = args.out or f"runs/{Path(args.scene).stem}"
    # Build once up front so that bad input fails before any file is written (GL probed first:
    # a crashing driver is one warning line here, not a Python warning from the session).
    _isolate_gl(str(config.to_dict()["modeling"]["backend"]))
    modeling.build_session(config)
    if config.modeling.get("resolution") == "auto":
        print(f"resolution auto: {config.auto_resolution():g} m (follows the object's size)")
    result = modeling.run_modeling(config, out, resume=args.resume, progress=not args.quiet)
    print(modeling.summary_table(result.log))
    print(f"wrote {Path(out) / 'run_log.json'} (and grids/, views/, coverage.png, montage.png)")
    return 0


def _preset_names() -> list[str]:
    from .config import preset_names

    return preset_names()


def _cmd_export(args: argparse.Namespace) -> int:
    from .viz import export

    try:
        written = export.export_run(
            args.run, args.out, view=args.view, mesh=not args.no_mesh, frame=args.frame
        )
    except ImportError as error:
        raise CliError(str(error)) from None
    for what, path in written.items():
        print(f"{what:>11}: {path}")
    return 0


def _cmd_reproduce(args: argparse.Namespace) -> int:
    import dataclasses
    import json

    from . import paper

    config = paper.QUICK if args.quick else paper.FULL
    changes = {
        k: v
        for k, v in (("scene", args.scene), ("half", args.half), ("step", args.step))
        if v is not None
    }
    if args.criterion_seeds is not None:
        if args.criterion_seeds < 0:
            raise CliError(f"--criterion-seeds must be >= 0, got {args.criterion_seeds}")
        changes["criterion_seeds"] = args.criterion_seeds
    if args.deltas is not None:
        changes["deltas"] = tuple(float(d) for d in args.deltas.split(","))
    if changes.get("half", 1.0) <= 0 or changes.get("step", 1.0) <= 0:
        raise CliError("--half and --step must be > 0")
    if args.processes < 0:
        raise CliError(f"--processes must be >= 0, got {args.processes}")
    config = dataclasses.replace(config, **changes)
    full_size: paper.FullSizeConfig | bool = not args.no_full_size
    if full_size and args.full_size_seeds is not None:
        if args.full_size_seeds < 0:
            raise CliError(f"--full-size-seeds must be >= 0, got {args.full_size_seeds}")
        base = paper.QUICK_FULL_SIZE if args.quick else paper.FULL_SIZE
        full_size = dataclasses.replace(
            base,
            seeds=args.full_size_seeds,
            range_seeds=min(base.range_seeds, args.full_size_seeds),
        )
        full_size = full_size if args.full_size_seeds > 0 else False
    record = paper.reproduce(
        args.out,
        quick=args.quick,
        config=config,
        processes=args.processes,
        cache=args.cache,
        full_size=full_size,
    )
    print(f"wrote {args.out} ({record['seconds']:g} s)")
    print(json.dumps({k: record[k] for k in ("fig2", "fig3")}, indent=2))
    return 0


def _cmd_view(args: argparse.Namespace) -> int:
    from .viz import report

    try:
        path = report.write_report(args.run, args.out, true_object=not args.no_object)
    except ImportError as error:
        raise CliError(str(error)) from None
    print(f"wrote {path} ({path.stat().st_size / 1e6:.1f} MB, opens offline in a browser)")
    return 0


def _stages() -> list[str]:
    return [n for n in dir(_core) if type(getattr(_core, n)).__name__ == "module"]


def _resolution(text: str) -> float | str:
    if text == "auto":
        return "auto"
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not (value > 0 and value < float("inf")):
        raise CliError(f"--resolution must be 'auto' or a voxel size > 0 in m, got {text!r}")
    return value


def _seed(text: str) -> int:
    """--seed: an integer >= 0 (a negative one reached the C++ binding as a traceback)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid seed {text!r}: an integer >= 0") from None
    if value < 0 or value >= 2**64:
        raise argparse.ArgumentTypeError(f"invalid seed {value}: an integer in [0, 2^64)")
    return value


class _OneLineErrors(argparse.ArgumentParser):
    """Usage errors as one line ("humanoid-nbv model: error: ...") and exit code 2, like every
    other bad input of the command; --help still shows the usage. Subcommand parsers inherit
    the class."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    render = getattr(_core, "render", None)  # a build without the render stage has none
    backends = render.visibility_backend_names() if render is not None else []
    parser = _OneLineErrors(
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

    model = sub.add_parser(
        "model",
        help="model an object autonomously (the paper's simulation, §III-B)",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="""\
Model an object autonomously: view after view the robot's stereo camera carves an
occupancy grid, the NEWUOA next-best-view search picks the next camera pose, and the
whole-body posture generator makes the robot reach it (a pose it cannot reach becomes a
forbidden pose and the search runs again). Stops at the coverage target, when the expected
gain is too small, or at the view budget.

Writes into --out (default runs/<scene>):
  run_log.json        every view: poses, posture, predicted/revealed unknown, coverage,
                      posture attempts and reasons, timings (schema: docs/run_log.md)
  grids/view_NN.bt    the grid after each view (OctoMap, view it with octovis)
  views/view_NN.png   each view: known voxels blue, unknown green, robot and frustum
  coverage.png        coverage against views;  montage.png  all views and the model
  checkpoint/         state after the last view, for --resume""",
        epilog="""\
examples:
  humanoid-nbv model --preset house                  # the built-in house -> runs/house
  humanoid-nbv model --scene small --max-views 4 --out runs/small
  humanoid-nbv model --scene my_statue.stl --params params.toml
  humanoid-nbv model --out runs/house --resume       # continue an interrupted run

parameter file (JSON or TOML), every section and key optional (every field, its unit,
range and default: docs/configuration.md), e.g. params.toml:
  [modeling]   # ModelingOptions: max_views, coverage_target, min_expected_gain, ...
  coverage_target = 0.9
  [nbv]        # NbvParameters: lambda_*, z_min, z_max, d_min, pitch_min, start_offsets, ...
  d_min = 0.7
  [posture]    # PostureOptions: time_limit, max_iterations, ...
  [camera]     # StereoCamera: width, height, fov_deg, baseline, min_range, max_range, ...
  [observable] # ObservableOptions: position_spacing, heights, reach (the observable voxels)
  [scene]      # obstacles = [{min = [x,y,z], max = [x,y,z], occludes_view = false}]
  scale = 0.001                # a mesh file in millimetres;  up_axis = "y"  for a y-up file""",
    )
    model.add_argument(
        "--scene",
        default="house",
        help="built-in scene (bust, figure, house, house_obstacle, sculpture, small) or a mesh "
        "file (.obj/.ply/.stl, metres, placed on the ground); default house",
    )
    model.add_argument(
        "--scale",
        type=float,
        default=None,
        help="a mesh file's scale factor, e.g. 0.001 for millimetres (default 1; [scene] scale)",
    )
    model.add_argument(
        "--up-axis",
        default=None,
        choices=["z", "-z", "y", "-y", "x", "-x"],
        help="a mesh file's up axis, turned into +z (default z; y for y-up exports; "
        "[scene] up_axis)",
    )
    model.add_argument(
        "--resolution",
        default=None,
        help="grid voxel size in m, or 'auto': follows the object's size (reported; default "
        "0.1; [modeling] resolution)",
    )
    model.add_argument("--out", default=None, help="output folder (default runs/<scene>)")
    model.add_argument(
        "--robot",
        default=None,
        help="robot file (.toml: URDF + SRDF + frames, docs/robot_and_posture.md) or a bare "
        "URDF (default: the shipped HRP-2-like robot)",
    )
    model.add_argument("--camera-frame", default=None, help="URDF frame of the head camera")
    model.add_argument("--left-sole", default=None, help="URDF frame of the left sole")
    model.add_argument("--right-sole", default=None, help="URDF frame of the right sole")
    model.add_argument(
        "--preset",
        default=None,
        choices=_preset_names(),
        help="settings shipped for a scene (house: NBV starts inside, d_min for the door); "
        "--params applies on top",
    )
    model.add_argument("--params", default=None, help="parameter file (.json or .toml), see below")
    model.add_argument(
        "--seed", type=_seed, default=1, help="random seed, an integer >= 0 (default 1)"
    )
    model.add_argument(
        "--max-views",
        type=int,
        default=None,
        help=f"view budget (default {_core.modeling.ModelingOptions().max_views})",
    )
    model.add_argument(
        "--backend",
        default=None,
        choices=["auto", *backends],
        help="visibility counter for N_uv (default auto: GL, else the exact CPU ray cast)",
    )
    model.add_argument(
        "--workers",
        type=int,
        default=None,
        help="worker processes of each NBV search, one GL context each (default 0: one per "
        "core; 1: none); the views are the same for any count",
    )
    model.add_argument(
        "--resume", action="store_true", help="continue the run in --out from its last view"
    )
    model.add_argument("--no-pictures", action="store_true", help="skip the PNG pictures")
    model.add_argument("--quiet", action="store_true", help="no progress bars")
    model.set_defaults(func=_cmd_model)

    export = sub.add_parser(
        "export",
        help="write a run's final model as PLY point cloud and mesh, and its camera path",
        description="Write beside the run (or into --out): model.ply (occupied voxel centres), "
        "model_mesh.ply (marching cubes on the occupancy) and trajectory.txt (TUM RGB-D format: "
        "index tx ty tz qx qy qz qw, camera-to-world). The grid itself is grids/view_NN.bt.",
    )
    export.add_argument("run", help="run folder (the --out of humanoid-nbv model)")
    export.add_argument("--out", default=None, help="output folder (default: the run folder)")
    export.add_argument(
        "--view", type=int, default=-1, help="position of the view in the log (default -1: last)"
    )
    export.add_argument(
        "--frame",
        choices=["optical", "head"],
        default="optical",
        help="camera frame of trajectory.txt: optical (x right, y down, z forward; default) "
        "or head (x forward, y left, z up)",
    )
    export.add_argument("--no-mesh", action="store_true", help="skip model_mesh.ply")
    export.set_defaults(func=_cmd_export)

    view = sub.add_parser(
        "view",
        help="write a run's interactive report (report.html: 3-D view, coverage, views table)",
        description="Write report.html into the run folder (or --out): one self-contained file "
        "that opens offline in a browser: the grid's known and unknown voxels after every view "
        "(slider), camera path and frusta, the robot's capsules, the true object, the coverage "
        "curve, the per-view table, the parameters and the stop reason.",
    )
    view.add_argument("run", help="run folder (the --out of humanoid-nbv model)")
    view.add_argument("--out", default=None, help="HTML file (default: RUN/report.html)")
    view.add_argument("--no-object", action="store_true", help="leave the true object out")
    view.set_defaults(func=_cmd_view)

    reproduce = sub.add_parser(
        "reproduce",
        help="measure the paper's claims and write docs/paper_reproduction.md",
        description="Run the paper's experiments this engine can (Fig. 2 with and without the "
        "landmark term, Fig. 3 with a converged per-position search, the δ sweep, NEWUOA "
        "restarts and starts, the voxel and pixel criteria, the house against the stereo "
        "range) and write one table 'claim | paper | this engine | how measured' "
        "with its figures (humanoid_nbv.paper).",
    )
    reproduce.add_argument(
        "--quick", action="store_true", help="the quick configuration (paper.QUICK)"
    )
    reproduce.add_argument(
        "--out", default="docs/paper_reproduction.md", help="the report (Markdown)"
    )
    reproduce.add_argument("--processes", type=int, default=2, help="worker processes (0: none)")
    reproduce.add_argument("--scene", default=None, help="built-in scene (default sculpture)")
    reproduce.add_argument("--half", type=float, default=None, help="landscapes span ±HALF m")
    reproduce.add_argument("--step", type=float, default=None, help="landscape spacing, m")
    reproduce.add_argument("--deltas", default=None, help="δ sweep, comma-separated")
    reproduce.add_argument(
        "--criterion-seeds", type=int, default=None, help="seeds of the voxel/pixel runs (0: none)"
    )
    reproduce.add_argument(
        "--full-size-seeds",
        type=int,
        default=None,
        help="seeds of the full-size runs (house and sculpture criteria, house against the "
        "stereo range; 0: not run)",
    )
    reproduce.add_argument(
        "--no-full-size", action="store_true", help="skip the full-size runs (issue 15 items 2-3)"
    )
    reproduce.add_argument(
        "--cache",
        default=None,
        help="folder of pickled Fig. 2/3 results and full-size run records to reuse (shared "
        "with scripts/make_figures.py)",
    )
    reproduce.set_defaults(func=_cmd_reproduce)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    from .render import use_single_threaded_llvmpipe

    use_single_threaded_llvmpipe()  # the launcher's choice for llvmpipe (BENCHMARKS.md, render)
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except (CliError, ValueError, OSError) as error:
        message = " ".join(str(error).split())
        print(f"humanoid-nbv: error: {message}", file=sys.stderr)
        return 2
    except RuntimeError as error:
        message = " ".join(str(error).split())
        print(f"humanoid-nbv: error: {message}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("humanoid-nbv: interrupted (resume with --resume)", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
