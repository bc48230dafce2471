"""The paper-reproduction experiments (humanoid_nbv.paper): the configuration, the Fig. 2 pair,
the δ sweep, the restart study, the criterion study, the result cache, and Fig. 2 / Fig. 3 drawn
once for the report and the README."""

from __future__ import annotations

import dataclasses
import os
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np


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
        from ..studies import CarvingSetup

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
    from .. import studies
    from ..viz.landscape_plots import landscape_optimum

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
    from .. import studies
    from ..core import pose_l1_distance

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
    from ..core import CameraPose

    return CameraPose([float(x) for x in v[:3]], [float(x) for x in v[3:]])


def restart_study(config: ReproduceConfig) -> list[dict[str, Any]]:
    """§II-E's two techniques from the carving pose: the best f_e of the NEWUOA search with
    and without restarts, with one start and with the start pattern."""
    from .. import studies
    from ..nbv import search_next_best_view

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

    from .. import modeling as _modeling
    from ..studies import QUICK_RUN_OPTIONS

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
    """compute(), or its pickle in `folder` (created if missing, before computing) under `name`
    and a hash of `config` and of the library's build (sweeps.build_identity: another build's
    pickle is not read back as current), written when missing; folder None: always compute.
    Returns (value, read_from_cache). Pickles are a cache of this machine's own results: only
    read folders this program wrote."""
    import hashlib
    import pickle

    from ..sweeps import build_identity

    if folder is None:
        return compute(), False
    Path(folder).mkdir(parents=True, exist_ok=True)
    keyed = repr((dataclasses.asdict(config), build_identity()))
    key = hashlib.sha256(keyed.encode()).hexdigest()[:16]
    path = Path(folder) / f"{name}-{key}.pkl"
    if path.is_file():
        return pickle.loads(path.read_bytes()), True
    value = compute()
    from .._durable import write_bytes_durably

    write_bytes_durably(path, pickle.dumps(value))
    return value, False


@dataclasses.dataclass
class Figures:
    """Fig. 2 and Fig. 3 as drawn by :func:`draw_figures`."""

    fig2: dict[str, Any]  #: fig2_pair's result
    fig3: Any  #: studies.fig3_study's Fig3Study
    carved: Any  #: the carved scene (studies.carve_once)
    fig2_seconds: float  #: wall time of the two Fig. 2 landscapes (0 when cached)
    fig3_seconds: float  #: wall time of the Fig. 3 study (0 when cached)
    read_from_cache: set[str]  #: of "fig2", "fig3": the ones read from the cache


def draw_figures(
    config: ReproduceConfig,
    folder: str | os.PathLike[str],
    *,
    cache: str | os.PathLike[str] | None = None,
    processes: int | None = 2,
    carved: Any = None,
) -> Figures:
    """Computes (or reads from `cache`, see :func:`cached`) the Fig. 2 pair and the Fig. 3 study
    of `config` and draws them as ``fig2_landscape.png`` and ``fig3_forbidden_pose.png`` in
    `folder`: the README's pictures (scripts/make_figures.py) and the report's
    (:func:`reproduce`) are the same code. `carved`: the scene of ``config.setup()`` when the
    caller has carved it already."""
    from .. import studies, viz

    folder = Path(folder)
    setup = config.setup()
    xs = ys = config.axis()
    read: set[str] = set()
    t0 = time.perf_counter()
    fig2, was = cached(cache, "fig2", config, lambda: fig2_pair(config, processes))
    fig2_seconds = 0.0 if was else time.perf_counter() - t0
    read |= {"fig2"} if was else set()
    carved = carved if carved is not None else studies.carve_once(setup)
    viz.plot_fig2(
        fig2["landscape"],
        carved.scene,
        carved.snapshot,
        carved.carving_pose,
        folder / "fig2_landscape.png",
        compare=fig2["without_landmarks"],
    )
    t0 = time.perf_counter()
    fig3, was = cached(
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
    fig3_seconds = 0.0 if was else time.perf_counter() - t0
    read |= {"fig3"} if was else set()
    viz.plot_fig3(
        fig3.before,
        fig3.after,
        fig3.forbidden,
        folder / "fig3_forbidden_pose.png",
        carving_pose=carved.carving_pose,
        object_bounds=carved.scene.object_bounds(),
    )
    return Figures(fig2, fig3, carved, fig2_seconds, fig3_seconds, read)
