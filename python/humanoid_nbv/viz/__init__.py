"""Pictures, interactive views, reports and exports of humanoid_nbv's grids, landscapes,
postures and runs: the library's one plotting home.

Static pictures (matplotlib, always available; drawn on their own Agg canvas, never through
pyplot, so importing or calling these never changes the user's matplotlib backend):

- :func:`plot_grid`: grid states as slices or a 3-D view;
- :func:`plot_landscape`, :func:`plot_fig2`, :func:`plot_fig3`, :func:`plot_scene`: the
  evaluation function's landscapes (paper Fig. 2 and 3) and the object;
- :func:`plot_posture`: a humanoid posture (capsules, soles, support polygon, CoM, frustum);
- :func:`plot_view`, :func:`plot_coverage`, :func:`plot_montage`: a run's Fig. 4-like pictures;
- :func:`plot_planner_comparison`: coverage against views of several planners, seed bands;
- :func:`save_png`: a Figure to a PNG file, durably (temporary name, fsync, rename).

Every 3-D picture has equal axes (one metre the same length along x, y and z).

A run folder (runs/<name>/, humanoid-nbv model --out):

- :func:`show_run` (Jupyter) and :func:`write_report` (report.html, ``humanoid-nbv view``): the
  interactive 3-D view with a slider over views, the coverage curve, the per-view table, the
  parameters and the stop reason, in one self-contained page that opens offline (the optional
  extra ``viz``: plotly);
- :func:`export_run` (``humanoid-nbv export``): model.ply, model_mesh.ply (marching cubes,
  scikit-image, extra ``viz``) and trajectory.txt (TUM RGB-D format);
- :func:`load_run`: the run log, the grid after any view, the run's robot, camera and scene.
"""

from __future__ import annotations

from ._mpl import STATE_COLOURS, save_png, set_axes_equal
from .export import export_run
from .grid_plots import plot_grid
from .interactive import show_run
from .landscape_plots import LANDSCAPE_STYLES, plot_fig2, plot_fig3, plot_landscape, plot_scene
from .planner_plots import plot_planner_comparison
from .posture_plot import plot_posture
from .report import report_html, write_report
from .run_files import Run, load_run
from .run_plots import plot_coverage, plot_montage, plot_view

__all__ = [
    "LANDSCAPE_STYLES",
    "Run",
    "STATE_COLOURS",
    "export_run",
    "load_run",
    "plot_coverage",
    "plot_fig2",
    "plot_fig3",
    "plot_grid",
    "plot_landscape",
    "plot_montage",
    "plot_planner_comparison",
    "plot_posture",
    "plot_scene",
    "plot_view",
    "report_html",
    "save_png",
    "set_axes_equal",
    "show_run",
    "write_report",
]
