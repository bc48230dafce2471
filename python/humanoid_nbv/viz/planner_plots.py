"""Coverage against views of several view planners (studies.compare_planners' table)."""

from __future__ import annotations

import os
from typing import Any

import numpy as np

from ._mpl import new_figure, save_png


def plot_planner_comparison(
    table: Any, path: str | os.PathLike[str] | None = None, *, band: str = "minmax"
) -> Any:
    """One panel per scene: the mean observable coverage over the seeds against views sensed,
    one line per planner, with a band over the seeds (``band="minmax"``: min to max;
    ``"std"``: mean ± one standard deviation). ``table``: the DataFrame of
    :func:`humanoid_nbv.studies.compare_planners`. Returns the Figure (and writes a PNG when
    ``path`` is given)."""
    if band not in ("minmax", "std"):
        raise ValueError(f"band must be 'minmax' or 'std', got {band!r}")
    missing = {"scene", "planner", "seed", "views", "coverage"} - set(table.columns)
    if missing:
        raise ValueError(f"the table lacks the column(s) {sorted(missing)}")
    scenes = list(dict.fromkeys(table["scene"]))
    planners = list(dict.fromkeys(table["planner"]))
    fig = new_figure((4.2 * len(scenes), 3.4))
    for i, scene in enumerate(scenes):
        ax = fig.add_subplot(1, len(scenes), i + 1)
        for planner in planners:
            part = table[(table["scene"] == scene) & (table["planner"] == planner)]
            if part.empty:
                continue
            grouped = part.groupby("views")["coverage"]
            views = np.asarray(grouped.mean().index, dtype=float)
            mean = grouped.mean().to_numpy()
            if band == "minmax":
                lo, hi = grouped.min().to_numpy(), grouped.max().to_numpy()
            else:
                sd = np.nan_to_num(grouped.std().to_numpy())
                lo, hi = mean - sd, mean + sd
            (line,) = ax.plot(views, mean, label=planner, lw=1.6)
            ax.fill_between(views, lo, hi, color=line.get_color(), alpha=0.18, lw=0)
        ax.set_title(str(scene))
        ax.set_xlabel("views sensed")
        ax.set_ylim(0.0, 1.02)
        ax.grid(alpha=0.3)
        if i == 0:
            ax.set_ylabel("observable coverage")
            ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    if path is not None:
        save_png(fig, path)
    return fig
