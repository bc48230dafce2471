"""The paper's claims measured with this engine (issue 15): ``humanoid-nbv reproduce [--quick]``.

:func:`reproduce` runs the experiments below on the sculpture carved once (the state of the
paper's Fig. 2) and writes a Markdown report — one table "claim | paper | this engine | how
measured" — with its figures, and the numbers as JSON beside it:

- Fig. 2 (§II-D): f_e over XY at z = 1.3 m over the paper's extent (±15 m) with the modeling
  loop's stereo range applied (render far plane = the camera's max range), with and without
  the landmark term (λl = 0): where the lowest f_e lies, and N_uv there.
- Fig. 3 (§III-A): the pair before / after a forbidden pose with the converged per-position
  search of studies.fig3_study (the two searches share their starts): f_e after ≥ f_e before
  at every position, exactly; and how many positions the independent searches got wrong.
- The δ sweep (§III-A, "small δ: ... a change of orientation is enough to set the constraint
  inactive"): the rise of f_e at and around the forbidden position against δ.
- NEWUOA's two techniques (§II-E): restarts from the optimum found and the multi-start
  pattern, each on and off, from the carving pose.
- The voxel against the pixel criterion (§III-B) on modeling runs of the small scene, with λn
  of the pixel criterion set by a stated rule (pixels per voxel measured on the first view)
  and unbalanced (λn = 1).

Everything is deterministic (seeded carving and runs, exact ray-cast counter); the timings are
wall times of this machine. The full-size experiments of issue 15 (the criteria on the house and
sculpture at 0.1 / 0.2 m, coverage against stereo range) are not part of it yet: the report
says so.
"""

from __future__ import annotations

import dataclasses
import json
import os
import platform
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "FULL",
    "QUICK",
    "ReproduceConfig",
    "criterion_study",
    "delta_sweep",
    "fig2_pair",
    "reproduce",
    "restart_study",
]


@dataclasses.dataclass(frozen=True)
class ReproduceConfig:
    """Sizes of the reproduction run.

    Attributes:
        scene: built-in scene carved once (the paper's Fig. 2 object is 3 m high: "sculpture").
        carving_pose: (x, y, z, θx, θy, θz) of the carving view, m and rad.
        half: the landscapes span ±half m in x and y (the paper: 15).
        step: their spacing, m (the paper: 0.1).
        height: camera height, m (the paper: 1.3).
        render_width: pixels of the visibility renders (height 3/4 of it).
        max_restarts, max_evaluations_per_run: the orientation search per position.
        forbidden_xy: where Fig. 3's forbidden pose is taken (the pose found there initially).
        delta: δ of Fig. 3, 1/(m + rad).
        deltas: the δ sweep.
        sweep_half: the δ sweep's window: ±sweep_half m around forbidden_xy, at `step`.
        criterion_seeds: seeds of the voxel / pixel criterion runs (0: not run).
    """

    scene: str = "sculpture"
    carving_pose: tuple[float, ...] = (-6.0, 0.0, 1.3, 0.0, 0.0, 0.0)
    half: float = 15.0
    step: float = 1.0
    height: float = 1.3
    render_width: int = 80
    max_restarts: int = 2
    max_evaluations_per_run: int = 150
    forbidden_xy: tuple[float, float] = (4.0, 4.0)
    delta: float = 1.0
    deltas: tuple[float, ...] = (0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0)
    sweep_half: float = 1.0
    criterion_seeds: int = 3

    def setup(self):
        from .studies import CarvingSetup

        return CarvingSetup(
            scene=self.scene,
            resolution=0.1,
            carving_pose=tuple(float(v) for v in self.carving_pose),
            landmarks=20,
            backend="raycast",
            render_width=self.render_width,
            render_height=self.render_width * 3 // 4,
        ).with_parameters(
            max_restarts=self.max_restarts, max_evaluations_per_run=self.max_evaluations_per_run
        )

    def axis(self, half: float | None = None, centre: float = 0.0) -> list[float]:
        """Positions centre + k·step, |k·step| ≤ half (so `centre` is one of them), m."""
        h = self.half if half is None else half
        n = int(np.floor(h / self.step + 1e-9))
        return [round(centre + k * self.step, 9) for k in range(-n, n + 1)]


#: The configuration of docs/paper_reproduction.md: ±15 m at 1 m (the paper's extent at 10×
#: its spacing: 961 positions), a few minutes on 2 processes.
FULL = ReproduceConfig()
#: ``--quick``: ±15 m at 1.5 m, 40×30 renders, 80 evaluations a run, δ window ±1.5 m (≈ 1-3 min on 2
#: processes).
QUICK = ReproduceConfig(step=1.5, render_width=40, max_evaluations_per_run=80, sweep_half=1.5)


def _side(x: float, centre_x: float, carving_x: float) -> str:
    """Which side of the object an XY position is on, seen from the carving camera."""
    return "carving side" if (x - centre_x) * (carving_x - centre_x) > 0 else "far side"


def fig2_pair(config: ReproduceConfig, processes: int | None = None) -> dict[str, Any]:
    """Fig. 2's landscape with the default weights and with λl = 0 (no landmark term), and
    where each puts its lowest f_e."""
    from . import studies
    from .viz.landscape_plots import landscape_optimum

    setup = config.setup()
    xs = ys = config.axis()
    t0 = time.perf_counter()
    with_l = studies.compute_landscape(setup, xs, ys, config.height, processes=processes)
    t1 = time.perf_counter()
    without = studies.compute_landscape(
        setup.with_parameters(lambda_l=0.0), xs, ys, config.height, processes=processes
    )
    t2 = time.perf_counter()
    centre = studies._object_centre(studies.carve_once(setup).scene)
    out: dict[str, Any] = {
        "landscape": with_l,
        "without_landmarks": without,
        "seconds": [round(t1 - t0, 1), round(t2 - t1, 1)],
        "evaluations": [int(with_l.total_evaluations), int(without.total_evaluations)],
        "positions": len(xs) * len(ys),
    }
    for key, land in (("with", with_l), ("without", without)):
        x, y = landscape_optimum(land)
        ix, iy = xs.index(x), ys.index(y)
        out[key] = {
            "xy": [x, y],
            "f_e": float(np.asarray(land.f_e)[iy, ix]),
            "N_uv": int(np.asarray(land.unknown_voxels)[iy, ix]),
            "K_l": float(np.asarray(land.k_l)[iy, ix]),
            "side": _side(x, float(centre[0]), float(config.carving_pose[0])),
            "max_N_uv": int(np.nanmax(land.unknown_voxels)),
        }
    return out


def delta_sweep(
    config: ReproduceConfig, before: Any = None, processes: int | None = None
) -> list[dict[str, Any]]:
    """For each δ of ``config.deltas``: the converged Fig. 3 pair on a window of ±sweep_half m
    around the forbidden position, and how much the constraint still shows there."""
    from . import studies
    from .core import pose_l1_distance

    setup = config.setup()
    fx, fy = config.forbidden_xy
    xs, ys = config.axis(config.sweep_half, fx), config.axis(config.sweep_half, fy)
    if before is None:
        before = studies.compute_landscape(setup, xs, ys, config.height, processes=processes)
    forbidden = studies._pose_at(before, (fx, fy))
    ix, iy = xs.index(round(fx, 9)), ys.index(round(fy, 9))
    rows = []
    for delta in config.deltas:
        study = studies.fig3_study(
            setup,
            xs,
            ys,
            config.height,
            forbidden=forbidden,
            delta=delta,
            before=before,
            processes=processes,
        )
        rise = np.asarray(study.after.f_e) - np.asarray(study.before.f_e)
        a = study.after
        found = [xs[ix], ys[iy], config.height, a.roll[iy, ix], a.pitch[iy, ix], a.yaw[iy, ix]]
        rows.append(
            {
                "delta": float(delta),
                "rise_at_forbidden": float(rise[iy, ix]),
                "max_rise": float(np.max(rise)),
                "min_rise": float(np.min(rise)),
                "mean_rise": float(np.mean(rise)),
                "cells_raised_over_1": int(np.sum(rise > 1.0)),
                "cells": int(rise.size),
                "orientation_change_rad": float(pose_l1_distance(_pose(found), _pose(forbidden))),
                "weighted_K_f_at_forbidden_xy": float(a.weighted_f[iy, ix]),
                "violations": int(study.violations),
            }
        )
    return rows


def _pose(v: Sequence[float]):
    from .core import CameraPose

    return CameraPose([float(x) for x in v[:3]], [float(x) for x in v[3:]])


def restart_study(config: ReproduceConfig) -> list[dict[str, Any]]:
    """§II-E's two techniques from the carving pose: the best f_e of the NEWUOA search with
    and without restarts, with one start and with the start pattern."""
    from . import studies
    from .nbv import search_next_best_view

    setup = config.setup()
    f = studies.make_evaluation_function(setup)
    base = setup.nbv_parameters()
    carving = _pose(config.carving_pose)
    rows = []
    for starts in ("one", "pattern"):
        for restarts in (0, 10):
            p = base.copy()
            p.max_restarts = restarts
            if starts == "one":
                p.start_offsets = [[0.0] * 6]
            t0 = time.perf_counter()
            r = search_next_best_view(f, carving, p)
            rows.append(
                {
                    "starts": len(p.start_offsets),
                    "max_restarts": restarts,
                    "f_e": float(r.breakdown.f_e),
                    "N_uv": int(r.breakdown.unknown_voxels),
                    "evaluations": int(r.evaluations),
                    "runs": int(sum(s.runs for s in r.starts)),
                    "converged_starts": int(sum(s.converged for s in r.starts)),
                    "seconds": round(time.perf_counter() - t0, 2),
                }
            )
    return rows


#: Coverage levels of the criterion study (fractions of the observable surface).
COVERAGE_LEVELS = (0.3, 0.5, 0.7, 0.9)


def _run_log(scene: str, seed: int, nbv: dict[str, Any], modeling: dict[str, Any]) -> dict:
    """The run log of one modeling run with studies' quick preset (no pictures)."""
    import copy
    import tempfile

    from . import modeling as _modeling
    from .studies import QUICK_RUN_OPTIONS

    sections = copy.deepcopy(QUICK_RUN_OPTIONS)
    sections["modeling"].update(modeling)
    config = _modeling.RunConfig(
        scene=scene,
        seed=int(seed),
        modeling=sections["modeling"],
        nbv=nbv,
        posture=sections["posture"],
        observable=sections["observable"],
        camera=sections["camera"],
        pictures=False,
    )
    with tempfile.TemporaryDirectory(prefix="hnbv_paper_") as out:
        return _modeling.run_modeling(config, out, progress=False).log


def _views_to(curve: Sequence[float], level: float) -> int | None:
    return next((k + 1 for k, c in enumerate(curve) if c >= level), None)


def criterion_study(
    scenes: Sequence[str] = ("small",), seeds: int = 3, max_views: int = 16
) -> list[dict[str, Any]]:
    """§III-B's voxel against pixel criterion on modeling runs (studies.QUICK_RUN_OPTIONS; NBV
    search: the default start pattern, 1 restart, 60 evaluations a run, d_min 0.5 m, z_max
    1.3 m; up to ``max_views`` views, coverage target 0.9): views to 30/50/70/90 %
    of the observable surface for criterion unknown_voxels (λn = 1), unknown_pixels with
    λn = 1 (unbalanced), and unknown_pixels with λn = 1 / (pixels per voxel) — the stated rule:
    pixels per voxel measured on the first view, i.e. expected_unknown / expected_unknown_voxels
    of the first planning step of the pixel run (its first posture attempt)."""
    # The quick preset's d_min and z_max, but the default start pattern, 1 restart and 60
    # evaluations a run: the preset's 3 starts without restarts and 25 evaluations a run leave
    # the voxel criterion's step-like f_e at N_uv = 0 after the first view (run stopped on
    # low_gain), which says nothing about the criterion.
    base = {"d_min": 0.5, "z_max": 1.3, "max_restarts": 1, "max_evaluations_per_run": 60}
    modeling = {
        "max_views": max_views,
        "coverage_target": 0.9,
        "stop_at_coverage_target": True,
        "min_expected_gain": 1.0,
        "min_gain_fraction": 0.0,
    }
    rows = []
    for scene in scenes:
        for seed in range(seeds):
            first = _run_log(scene, seed, {**base, "criterion": "unknown_pixels"}, {"max_views": 2})
            attempt = first["views"][0]["posture_attempts"][0]
            ppv = float(attempt["expected_unknown"]) / max(
                1.0, float(attempt["expected_unknown_voxels"])
            )
            for name, nbv in (
                ("voxels", {**base, "criterion": "unknown_voxels"}),
                ("pixels, λn = 1", {**base, "criterion": "unknown_pixels"}),
                (
                    "pixels, λn = 1/ppv",
                    {**base, "criterion": "unknown_pixels", "lambda_n": 1.0 / ppv},
                ),
            ):
                log = _run_log(scene, seed, nbv, modeling)
                curve = [float(v["coverage_observable"]) for v in log["views"]]
                rows.append(
                    {
                        "scene": scene,
                        "seed": seed,
                        "criterion": name,
                        "pixels_per_voxel": round(ppv, 3),
                        "views": len(curve),
                        "stop_reason": (log.get("result") or {}).get("stop_reason"),
                        "final_coverage": round(curve[-1], 4) if curve else 0.0,
                        **{
                            f"views_to_{int(100 * c)}": _views_to(curve, c) for c in COVERAGE_LEVELS
                        },
                    }
                )
    return rows


def cached(folder: str | os.PathLike[str] | None, name: str, config: ReproduceConfig, compute):
    """compute(), or its pickle in `folder` under `name` and a hash of `config` (written when
    missing; folder None: always compute). Returns (value, read_from_cache). Pickles are a
    cache of this machine's own results: only read folders this program wrote."""
    import hashlib
    import pickle

    if folder is None:
        return compute(), False
    key = hashlib.sha256(repr(dataclasses.asdict(config)).encode()).hexdigest()[:16]
    path = Path(folder) / f"{name}-{key}.pkl"
    if path.is_file():
        return pickle.loads(path.read_bytes()), True
    value = compute()
    from ._durable import write_bytes_durably

    write_bytes_durably(path, pickle.dumps(value))
    return value, False


def _fmt_xy(xy: Sequence[float]) -> str:
    return f"({xy[0]:g}, {xy[1]:g}) m"


def _table(rows: list[tuple[str, str, str, str]]) -> str:
    lines = ["| claim | paper | this engine | how measured |", "|---|---|---|---|"]
    for row in rows:
        lines.append(
            "| " + " | ".join(c.replace("|", "\\|").replace("\n", " ") for c in row) + " |"
        )
    return "\n".join(lines)


def reproduce(
    out: str | os.PathLike[str] = "docs/paper_reproduction.md",
    *,
    quick: bool = False,
    config: ReproduceConfig | None = None,
    processes: int | None = 2,
    results: str | os.PathLike[str] | None = None,
    cache: str | os.PathLike[str] | None = None,
) -> dict[str, Any]:
    """Runs the experiments and writes the report `out` (Markdown), its figures in
    ``<out's folder>/images/paper/`` and the numbers as JSON (``results``, default
    ``<out>.json`` beside the report). ``config``: default QUICK with ``quick`` else FULL.
    ``cache``: a folder of pickled Fig. 2 / Fig. 3 results (see :func:`cached`; shared with
    scripts/make_figures.py for the same configuration). Returns the numbers."""
    from . import studies, viz
    from ._durable import write_text_durably

    config = config if config is not None else (QUICK if quick else FULL)
    out = Path(out)
    images = out.parent / "images" / "paper"
    images.mkdir(parents=True, exist_ok=True)
    t_start = time.perf_counter()
    setup = config.setup()
    carved = studies.carve_once(setup)
    xs = ys = config.axis()

    fig2, fig2_cached = cached(cache, "fig2", config, lambda: fig2_pair(config, processes))
    viz.plot_fig2(
        fig2["landscape"],
        carved.scene,
        carved.snapshot,
        carved.carving_pose,
        images / "fig2_landscape.png",
        compare=fig2["without_landmarks"],
    )

    t0 = time.perf_counter()
    fig3, fig3_cached = cached(
        cache,
        "fig3",
        config,
        lambda: studies.fig3_study(
            setup,
            xs,
            ys,
            config.height,
            forbidden_xy=config.forbidden_xy,
            delta=config.delta,
            before=fig2["landscape"],
            processes=processes,
        ),
    )
    t_fig3 = time.perf_counter() - t0
    viz.plot_fig3(
        fig3.before,
        fig3.after,
        fig3.forbidden,
        images / "fig3_forbidden_pose.png",
        carving_pose=carved.carving_pose,
        object_bounds=carved.scene.object_bounds(),
    )
    rise = np.asarray(fig3.after.f_e) - np.asarray(fig3.before.f_e)

    t0 = time.perf_counter()
    sweep = delta_sweep(config, processes=processes)
    t_sweep = time.perf_counter() - t0
    _plot_delta_sweep(sweep, images / "delta_sweep.png")

    t0 = time.perf_counter()
    restarts = restart_study(config)
    t_restarts = time.perf_counter() - t0

    t0 = time.perf_counter()
    criteria = criterion_study(seeds=config.criterion_seeds) if config.criterion_seeds else []
    t_criteria = time.perf_counter() - t0

    camera_range = float(carved.camera.max_range)
    w, wo = fig2["with"], fig2["without"]
    grid_text = (
        f"±{config.half:g} m at {config.step:g} m ({fig2['positions']} positions), "
        f"z = {config.height:g} m"
    )
    search_text = (
        f"NEWUOA over (θx, θy, θz) per position, max_restarts {config.max_restarts}, "
        f"≤ {config.max_evaluations_per_run} evaluations a run, {config.render_width}×"
        f"{config.render_width * 3 // 4} ray-cast renders, far plane {camera_range:g} m"
    )
    best_restart = min(restarts, key=lambda r: r["f_e"])
    plain = next(r for r in restarts if r["starts"] == 1 and r["max_restarts"] == 0)
    rows = [
        (
            "Fig. 2: f_e over XY around an object carved once",
            "3 m high object, z = 1.3 m, x, y in [−15, 15] m every 0.1 m",
            f"{config.scene}, {grid_text}; the stereo range ({camera_range:g} m) applied "
            "as the render far plane, as in the modeling loop",
            f"studies.compute_landscape, {search_text}",
        ),
        (
            "Fig. 2: the landmark term keeps the optimum away from where N_uv is best, "
            "'near the opposite side of the perceived object face'",
            "optimum moved off the far side (figure only)",
            f"λl = 0: lowest f_e at {_fmt_xy(wo['xy'])} ({wo['side']}, N_uv {wo['N_uv']}); "
            f"default λl: at {_fmt_xy(w['xy'])} ({w['side']}, N_uv {w['N_uv']}, "
            f"K_l {w['K_l']:.3g})",
            "the same landscape with lambda_l = 0; side = sign of x − object centre against the "
            "carving camera's",
        ),
        (
            "Fig. 3: adding a forbidden pose (K_f ≥ 0) can only raise f_e",
            "implied (a penalty term)",
            f"converged pair: f_e after ≥ before at {rise.size - fig3.violations} of "
            f"{rise.size} positions (tolerance {fig3.tolerance:g}); the independent "
            f"searches: {fig3.independent_violations} positions lower after "
            f"(worst {fig3.independent_worst:.4g})",
            f"studies.fig3_study: both searches share their starts, {fig3.rounds} round(s), "
            f"{fig3.changed_last_round} positions changed in the last",
        ),
        (
            "Fig. 3: with a large δ the constraint appears clearly",
            "δ 'large' (value not given)",
            f"δ = {config.delta:g}: f_e rises by {float(rise.max()):.4g} at most, "
            f"{int(np.sum(rise > 1.0))} positions by > 1 (the cyan region of the figure)",
            f"forbidden pose = the pose found at {_fmt_xy(fig3.forbidden[:2])}, converged pair",
        ),
        (
            "§III-A: 'setting δ to a value small enough results in an evaluation similar to "
            "the initial one as a change of orientation ... is enough to set the constraint "
            "inactive'",
            "qualitative",
            "rise of f_e at the forbidden position against δ: "
            + ", ".join(f"δ {r['delta']:g}: {r['rise_at_forbidden']:.3g}" for r in sweep)
            + f". Small δ (δ {sweep[0]['delta']:g}): every position of the window rises "
            f"alike ({sweep[0]['min_rise']:.3g} to {sweep[0]['max_rise']:.3g}): f_e is the "
            "initial one shifted by ≈ λf, 'similar to the initial one' in shape, but no change "
            f"of orientation escapes it (λf·K_f {sweep[0]['weighted_K_f_at_forbidden_xy']:.3g} "
            "at the forbidden XY). It is at large δ "
            f"(δ {sweep[-1]['delta']:g}: λf·K_f {sweep[-1]['weighted_K_f_at_forbidden_xy']:.3g}) "
            "that a change of orientation sets the constraint inactive: with eq. 12 as printed "
            "(exp(−δ·D)) the paper's reason fits exp(−D/δ)",
            f"converged pairs on ±{config.sweep_half:g} m around the forbidden position "
            "(table below)",
        ),
        (
            "§II-E: restarting NEWUOA from its optimum and several starts improve the search",
            "qualitative",
            f"one start, no restart: f_e {plain['f_e']:.4g} (N_uv {plain['N_uv']}, "
            f"{plain['evaluations']} evaluations); best: {best_restart['starts']} starts, "
            f"max_restarts {best_restart['max_restarts']}: f_e {best_restart['f_e']:.4g} "
            f"(N_uv {best_restart['N_uv']}, {best_restart['evaluations']} evaluations)",
            "search_next_best_view from the carving pose on the carved sculpture (table below)",
        ),
        (
            "§III-B: voxel criterion needs up to 40 % fewer poses than the pixel criterion",
            "up to 40 % (big objects)",
            _criterion_summary(criteria),
            "modeling runs on the small scene (studies' quick preset with the default start "
            "pattern, 1 restart, 60 evaluations a run; up to 16 views, "
            f"{config.criterion_seeds} seeds; table below); λn of the pixel criterion = 1 / "
            "(pixels per voxel measured on the first view). The house and sculpture at 0.1 / "
            "0.2 m (issue 15 item 2) are not measured by this command",
        ),
        (
            "§III-B: the house modelled after 8 poses",
            "8 poses",
            "not measured by this command yet",
            "issue 15 item 3 (coverage against stereo range)",
        ),
    ]
    record = {
        "configuration": dataclasses.asdict(config),
        "quick": quick,
        "camera_max_range_m": camera_range,
        "fig2": {k: v for k, v in fig2.items() if k not in ("landscape", "without_landmarks")},
        "fig3": {
            "delta": fig3.delta,
            "forbidden_pose": [round(float(v), 6) for v in fig3.forbidden],
            "positions": int(rise.size),
            "violations": fig3.violations,
            "tolerance": fig3.tolerance,
            "independent_violations": fig3.independent_violations,
            "independent_worst": fig3.independent_worst,
            "rounds": fig3.rounds,
            "changed_last_round": fig3.changed_last_round,
            "max_rise": float(rise.max()),
            "evaluations": fig3.evaluations,
            "seconds": round(t_fig3, 1),
        },
        "delta_sweep": sweep,
        "delta_sweep_seconds": round(t_sweep, 1),
        "restarts": restarts,
        "restarts_seconds": round(t_restarts, 1),
        "criteria": criteria,
        "criteria_seconds": round(t_criteria, 1),
        "processes": processes,
        "read_from_cache": [n for n, c in (("fig2", fig2_cached), ("fig3", fig3_cached)) if c],
        "seconds": round(time.perf_counter() - t_start, 1),
        "machine": f"{platform.machine()}, {os.cpu_count()} cores (shared)",
        "load_average_1_5_15_min_at_end": [round(v, 1) for v in os.getloadavg()],
        "date_utc": time.strftime("%Y-%m-%d %H:%M", time.gmtime()),
    }
    text = _report(
        config, quick, rows, record, sweep, restarts, criteria, images.relative_to(out.parent)
    )
    write_text_durably(out, text)
    results = Path(results) if results is not None else out.with_suffix(".json")
    write_text_durably(results, json.dumps(record, indent=2) + "\n")
    return record


def _criterion_summary(rows: list[dict[str, Any]]) -> str:
    """Per criterion: mean views to each coverage level over the seeds that reach it."""
    if not rows:
        return "not measured (criterion_seeds = 0)"
    out = []
    for name in dict.fromkeys(r["criterion"] for r in rows):
        mine = [r for r in rows if r["criterion"] == name]
        cells = []
        for level in COVERAGE_LEVELS:
            reached = [r[f"views_to_{int(100 * level)}"] for r in mine]
            reached = [v for v in reached if v is not None]
            text = f"{np.mean(reached):.3g}" if reached else "never"
            if reached and len(reached) < len(mine):
                text += f" ({len(reached)}/{len(mine)} seeds)"
            cells.append(text)
        final = np.mean([r["final_coverage"] for r in mine])
        out.append(f"{name}: {' / '.join(cells)} views (final {100 * final:.0f} %)")
    ppv = np.mean([r["pixels_per_voxel"] for r in rows])
    levels = "/".join(f"{int(100 * c)}" for c in COVERAGE_LEVELS)
    return f"views to {levels} % — " + "; ".join(out) + f"; pixels per voxel {ppv:.3g}"


def _report(config, quick, rows, record, sweep, restarts, criteria, images: Path) -> str:
    command = "humanoid-nbv reproduce" + (" --quick" if quick else "")
    parts = [
        "# The paper, reproduced: Foissotte et al., ICIA 2009\n",
        f"Generated by `{command}` (humanoid_nbv.paper.reproduce) on {record['date_utc']} UTC, "
        f"{record['machine']}, {record['processes']} worker processes, "
        f"{record['seconds']:g} s. Every number below is rerun by that command; the numbers "
        "are also in the JSON file beside this one. "
        + (
            "**These rows come from the quick configuration** (coarser grid and renders)."
            if quick
            else "Configuration: humanoid_nbv.paper.FULL."
        )
        + "\n",
        (
            f"Read from the cache (`--cache`): {', '.join(record['read_from_cache'])} — the "
            "landscapes computed with the same configuration by scripts/make_figures.py (their "
            "timings in benchmarks/results/figures.json).\n"
            if record["read_from_cache"]
            else ""
        ),
        _table(rows) + "\n",
        "## Figures\n",
        f"![Fig. 2]({images.as_posix()}/fig2_landscape.png)\n",
        "Fig. 2: star = lowest f_e with the landmark term; circle = lowest f_e with λl = 0.\n",
        f"![Fig. 3]({images.as_posix()}/fig3_forbidden_pose.png)\n",
        "Fig. 3: both f_e panels share one colour scale; the cyan outline encloses the "
        "positions where f_e rose by more than 2 % of that scale. The per-position search is "
        "converged in the sense of studies.fig3_study: the two landscapes' searches share "
        "their starts, so f_e after ≥ f_e before everywhere (the difference panel is ≥ 0).\n",
        f"![δ sweep]({images.as_posix()}/delta_sweep.png)\n",
        "## δ sweep (eq. 12)\n",
        "| δ (1/(m+rad)) | f_e rise at the forbidden XY | min rise | max rise "
        "| positions raised > 1 | D(found, forbidden) at its XY | λf·K_f there |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in sweep:
        parts.append(
            f"| {r['delta']:g} | {r['rise_at_forbidden']:.4g} | {r['min_rise']:.4g} | "
            f"{r['max_rise']:.4g} | "
            f"{r['cells_raised_over_1']}/{r['cells']} | {r['orientation_change_rad']:.3g} | "
            f"{r['weighted_K_f_at_forbidden_xy']:.4g} |"
        )
    parts += [
        "",
        "## NEWUOA restarts and starts (§II-E), from the carving pose\n",
        "| starts | max_restarts | f_e | N_uv | evaluations | local runs | converged starts | s |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in restarts:
        parts.append(
            f"| {r['starts']} | {r['max_restarts']} | {r['f_e']:.5g} | {r['N_uv']} | "
            f"{r['evaluations']} | {r['runs']} | {r['converged_starts']} | {r['seconds']:g} |"
        )
    if criteria:
        levels = [f"views_to_{int(100 * c)}" for c in COVERAGE_LEVELS]
        parts += [
            "",
            "## Voxel against pixel criterion (§III-B), small scene\n",
            "| seed | criterion | pixels per voxel (first view) | views | stop | final coverage | "
            + " | ".join(f"views to {int(100 * c)} %" for c in COVERAGE_LEVELS)
            + " |",
            "|---|---|---|---|---|---|" + "---|" * len(levels),
        ]
        for r in criteria:
            parts.append(
                f"| {r['seed']} | {r['criterion']} | {r['pixels_per_voxel']:g} | {r['views']} | "
                f"{r['stop_reason']} | {r['final_coverage']:.3f} | "
                + " | ".join("never" if r[k] is None else str(r[k]) for k in levels)
                + " |"
            )
    parts += [
        "",
        "## Configuration\n",
        "```json",
        json.dumps(record["configuration"], indent=2),
        "```",
        "",
    ]
    return "\n".join(parts)


def _plot_delta_sweep(sweep: list[dict[str, Any]], path: Path) -> None:
    from .viz._mpl import new_figure, save_png

    fig = new_figure((6.4, 4.2))
    ax = fig.add_subplot(1, 1, 1)
    deltas = [r["delta"] for r in sweep]
    ax.semilogx(deltas, [r["rise_at_forbidden"] for r in sweep], "o-", label="at the forbidden XY")
    ax.semilogx(deltas, [r["mean_rise"] for r in sweep], "s--", label="mean over the window")
    ax.set_xlabel("δ of eq. 12 (1/(m + rad))")
    ax.set_ylabel("f_e after − f_e before")
    ax.set_title("Forbidden pose: how much f_e rises against δ (converged pairs)", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.subplots_adjust(left=0.14, right=0.97, bottom=0.13, top=0.9)
    save_png(fig, path, dpi=100)
