"""The full-size experiments of the reproduction (issue 15 items 2 and 3): §III-B's voxel
against pixel criterion on the house and the sculpture at two voxel sizes, and how many views
the house needs against the stereo camera's reach (its max_range and the voxel size), with the
field-of-view × range bound beside them.

Every run is one modeling run of the default configuration (the house with its preset, as
``humanoid-nbv model --scene house --preset house``) run through :func:`humanoid_nbv.sweeps.sweep`,
so an interrupted study resumes from its cache folder (one JSON file per finished run) and a
rerun with the same folder reads every run back instead of computing it.
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

from .experiments import COVERAGE_LEVELS

#: The criterion variants of §III-B, in report order. "1/ppv": λn of the pixel criterion is 1
#: over the pixels per voxel measured on the first view of the λn = 1 pixel run of the same
#: scene, voxel size and seed (the stated rule of :func:`humanoid_nbv.paper.criterion_study`).
CRITERIA = ("voxels", "pixels, λn = 1", "pixels, λn = 1/ppv")


@dataclasses.dataclass(frozen=True)
class FullSizeConfig:
    """Sizes of the full-size experiments.

    Attributes:
        scenes: built-in scenes of the criterion study (the paper's big object is a house).
        resolutions: voxel sizes of the criterion study, m.
        seeds: seeds 0 … seeds-1 of the criterion study.
        max_views: view budget per scene (a run stops earlier at 90 % observable coverage).
        ranges: stereo max_range values of the range study, m (the render far plane follows).
        range_resolutions: voxel sizes of the range study, m.
        range_seeds: seeds of the range study.
        range_scene: its scene.
        range_max_views: its view budget.
        processes: runs at once (each run uses one worker: modeling.workers = 1).
    """

    scenes: tuple[str, ...] = ("house", "sculpture")
    resolutions: tuple[float, ...] = (0.1, 0.2)
    seeds: int = 3
    max_views: tuple[tuple[str, int], ...] = (("house", 60), ("sculpture", 30))
    ranges: tuple[float, ...] = (10.0, 15.0, 20.0, 30.0)
    range_resolutions: tuple[float, ...] = (0.1, 0.2)
    range_seeds: int = 1
    range_scene: str = "house"
    range_max_views: int = 60
    processes: int = 2

    def budget(self, scene: str) -> int:
        return dict(self.max_views).get(scene, 30)


#: The configuration of docs/paper_reproduction.md (about an hour of 2 cores).
FULL_SIZE = FullSizeConfig()
#: ``reproduce --quick``: the house at 0.2 m, one seed, 12 views, two ranges (a few minutes).
QUICK_FULL_SIZE = FullSizeConfig(
    scenes=("house",),
    resolutions=(0.2,),
    seeds=1,
    max_views=(("house", 12),),
    ranges=(10.0, 20.0),
    range_resolutions=(0.2,),
    range_max_views=12,
)


def _preset(scene: str) -> dict[str, dict[str, Any]]:
    from ..config import load_preset, preset_names

    return load_preset(scene) if scene in preset_names() else {}


def _options(scene: str, resolution: float, max_views: int, camera: Mapping[str, Any] | None):
    """run_task options: the scene's preset (house) under the study's own modeling settings —
    the run goes on to 90 % of the observable surface or the budget (no gain stop, so the pixel
    criterion, whose gain is in pixels, is not stopped by a voxel threshold)."""
    preset = _preset(scene)
    modeling = {
        **preset.get("modeling", {}),
        "resolution": float(resolution),
        "max_views": int(max_views),
        "coverage_target": 0.9,
        "stop_at_coverage_target": True,
        "min_expected_gain": 1.0,
        "min_gain_fraction": 0.0,
        "workers": 1,
    }
    options: dict[str, Any] = {"modeling": modeling}
    if camera:
        options["camera"] = {**preset.get("camera", {}), **dict(camera)}
    for section in ("posture", "observable"):
        if section in preset:
            options[section] = preset[section]
    return options, dict(preset.get("nbv", {}))


def full_size_task(
    parameters: Mapping[str, Any], scene: str, seed: int, options: Mapping[str, Any] | None = None
) -> dict[str, Any]:
    """A sweep task (run_task's signature): run_task's outcomes plus the observable surface's
    voxel count and the pixels per voxel of the first planning step (its first posture
    attempt's expected unknown pixels over its expected unknown voxels; None when the run
    planned no view)."""
    import tempfile

    from .. import modeling
    from ..run_tasks import outcomes_of_log, task_config

    config = task_config(parameters, scene, seed, options)
    with tempfile.TemporaryDirectory(prefix="hnbv_full_size_") as out:
        log = modeling.run_modeling(config, out, progress=False).log
    ppv = None
    attempts = log["views"][0].get("posture_attempts") or [] if log["views"] else []
    if attempts and attempts[0].get("expected_unknown_voxels"):
        a = attempts[0]
        ppv = float(a["expected_unknown"]) / float(a["expected_unknown_voxels"])
    return {
        **outcomes_of_log(log),
        "observable_voxels": int(log["ground_truth"]["observable_voxels"]),
        "pixels_per_voxel": ppv,
    }


def _finite(value: Any) -> float | None:
    """A positive finite float, or None (the sweep's table holds a missing value as NaN)."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) and v > 0 else None


def _views_to(curve: Sequence[float], level: float) -> int | None:
    return next((k + 1 for k, c in enumerate(curve) if c >= level), None)


def _row(outcome: Mapping[str, Any], **keys: Any) -> dict[str, Any]:
    curve = [float(c) for c in outcome["coverage_curve"]]
    return {
        **keys,
        "views": int(outcome["views"]),
        "stop_reason": outcome["stop_reason"],
        "final_coverage": round(curve[-1], 4) if curve else 0.0,
        "coverage_after_8": round(curve[7], 4) if len(curve) >= 8 else None,
        "seconds": round(float(outcome["seconds"]), 1),
        **{f"views_to_{int(100 * c)}": _views_to(curve, c) for c in COVERAGE_LEVELS},
    }


def _sweep(parameter_sets, scene, seeds, options, cache, executor):
    from ..sweeps import sweep

    return sweep(
        parameter_sets,
        scene,
        seeds,
        options,
        executor=executor,
        cache_dir=cache,
        task=full_size_task,
        progress=False,
        keep_curves=True,
    )


def _cache(folder: str | os.PathLike[str] | None, name: str) -> Path | None:
    return None if folder is None else Path(folder) / name


def criterion_rows(
    config: FullSizeConfig = FULL_SIZE,
    cache: str | os.PathLike[str] | None = None,
    executor: Any = None,
) -> list[dict[str, Any]]:
    """The three criteria of :data:`CRITERIA` on every scene × voxel size × seed: one row per
    run (scene, resolution, seed, criterion, pixels_per_voxel, λn, views, stop_reason,
    final_coverage, coverage_after_8, seconds, views_to_30 … views_to_90)."""
    rows = []
    seeds = list(range(config.seeds))
    for scene in config.scenes:
        for resolution in config.resolutions:
            options, nbv = _options(scene, resolution, config.budget(scene), None)
            cache_dir = _cache(cache, "criteria")
            first = _sweep(
                [
                    {**nbv, "criterion": "unknown_voxels"},
                    {**nbv, "criterion": "unknown_pixels"},
                ],
                scene,
                seeds,
                options,
                cache_dir,
                executor,
            )
            pixel = first[first["criterion"] == "unknown_pixels"].set_index("seed")
            ppv = {s: _finite(pixel.loc[s, "pixels_per_voxel"]) for s in seeds}
            balanced = [s for s in seeds if ppv[s]]
            # One sweep per seed (each seed's λn comes from its own first view), run side by
            # side from threads so that the executor's processes stay busy.
            with ThreadPoolExecutor(max(1, len(balanced))) as threads:
                futures = {
                    s: threads.submit(
                        _sweep,
                        [{**nbv, "criterion": "unknown_pixels", "lambda_n": 1.0 / float(ppv[s])}],
                        scene,
                        [s],
                        options,
                        cache_dir,
                        executor,
                    )
                    for s in balanced
                }
                second = {s: f.result() for s, f in futures.items()}
            for seed in seeds:
                keys = {"scene": scene, "resolution": resolution, "seed": seed}
                p = None if ppv[seed] is None else round(float(ppv[seed]), 3)
                v = first[(first["criterion"] == "unknown_voxels") & (first["seed"] == seed)]
                rows.append(
                    _row(v.iloc[0], **keys, criterion=CRITERIA[0], pixels_per_voxel=p, lambda_n=1.0)
                )
                rows.append(
                    _row(
                        pixel.loc[seed],
                        **keys,
                        criterion=CRITERIA[1],
                        pixels_per_voxel=p,
                        lambda_n=1.0,
                    )
                )
                if seed in second:
                    rows.append(
                        _row(
                            second[seed].iloc[0],
                            **keys,
                            criterion=CRITERIA[2],
                            pixels_per_voxel=p,
                            lambda_n=round(1.0 / float(ppv[seed]), 6),
                        )
                    )
    return rows


def frustum_area(camera: Any, distance: float) -> float:
    """Area of the sensor frustum's cross-section at `distance` along the optical axis, m²:
    (width / fx) · (height / fy) · distance² for its pinhole intrinsics (StereoCamera)."""
    k = camera.intrinsics
    return (k.width / k.fx) * (k.height / k.fy) * distance * distance


def range_rows(
    config: FullSizeConfig = FULL_SIZE,
    cache: str | os.PathLike[str] | None = None,
    executor: Any = None,
) -> list[dict[str, Any]]:
    """The house against the stereo range: per max_range × voxel size × seed, coverage after 8
    views, views to 30 … 90 %, and the field-of-view × range bound: the fewest views that can
    hold 90 % of the observable surface's area (observable voxels × resolution²) when each view
    takes in at most the frustum's cross-section at max_range — a lower bound (it ignores
    occlusion, incidence and overlap)."""
    from ..config import make_camera

    rows = []
    for resolution in config.range_resolutions:
        for max_range in config.ranges:
            camera = {"max_range": float(max_range)}
            options, nbv = _options(config.range_scene, resolution, config.range_max_views, camera)
            table = _sweep(
                [nbv],
                config.range_scene,
                list(range(config.range_seeds)),
                options,
                _cache(cache, "ranges"),
                executor,
            )
            area = frustum_area(make_camera(options["camera"]), float(max_range))
            for _, outcome in table.iterrows():
                surface = int(outcome["observable_voxels"]) * resolution * resolution
                rows.append(
                    {
                        **_row(
                            outcome,
                            scene=config.range_scene,
                            resolution=resolution,
                            max_range=float(max_range),
                            seed=int(outcome["seed"]),
                        ),
                        "observable_area_m2": round(surface, 1),
                        "frustum_area_m2": round(area, 3),
                        "views_bound_90": max(1, math.ceil(0.9 * surface / area)),
                    }
                )
    return rows


def full_size_study(
    config: FullSizeConfig = FULL_SIZE, cache: str | os.PathLike[str] | None = None
) -> dict[str, list[dict[str, Any]]]:
    """Both studies on one process pool of ``config.processes`` processes:
    ``{"criteria": criterion_rows(...), "ranges": range_rows(...)}``."""
    from ..sweeps import default_executor

    # One process even for processes = 1: a run's GL context must not live in this process.
    executor = default_executor(max(1, int(config.processes)))
    try:
        return {
            "criteria": criterion_rows(config, cache, executor),
            "ranges": range_rows(config, cache, executor),
        }
    finally:
        executor.shutdown(wait=True, cancel_futures=True)
