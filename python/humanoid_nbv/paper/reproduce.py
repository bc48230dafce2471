"""humanoid_nbv.paper.reproduce: every experiment, the report and its JSON numbers."""

from __future__ import annotations

import dataclasses
import json
import os
import platform
import time
from pathlib import Path
from typing import Any

import numpy as np

from .experiments import (
    FULL,
    QUICK,
    ReproduceConfig,
    criterion_study,
    delta_sweep,
    draw_figures,
    restart_study,
)
from .report import _criterion_summary, _fmt_xy, _plot_delta_sweep, _report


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
    from .. import studies
    from .._durable import write_text_durably

    config = config if config is not None else (QUICK if quick else FULL)
    out = Path(out)
    images = out.parent / "images" / "paper"
    images.mkdir(parents=True, exist_ok=True)
    t_start = time.perf_counter()
    setup = config.setup()
    carved = studies.carve_once(setup)

    figures = draw_figures(config, images, cache=cache, processes=processes, carved=carved)
    fig2, fig3 = figures.fig2, figures.fig3
    t_fig3 = figures.fig3_seconds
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
            "as the render far plane (the modeling loop's default stops the sculpture's at "
            "8.46 m: modeling.framing_far_plane)",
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
        "read_from_cache": sorted(figures.read_from_cache),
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
