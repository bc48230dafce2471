"""Parameter studies from Python: landscapes like the paper's Fig. 2-3 and sweeps of modeling runs.

Landscapes
    :class:`CarvingSetup` describes a scene carved once by one stereo view (the state of the
    paper's Fig. 2): :func:`carve_once` builds it, :func:`make_evaluation_function` gives the
    evaluation function f_e on it (counter from the render stage's factory), and
    :func:`compute_landscape` computes f_e and its terms over an XY grid of camera positions at a
    fixed height, split over worker processes. :func:`fig3_landscapes` computes the pair of
    Fig. 3 (before / after a forbidden pose). Plot them with humanoid_nbv.viz.

Sweeps
    :func:`sweep` runs :func:`run_task` (one run of the modeling stage,
    humanoid_nbv.modeling.run_modeling, reduced to a row of outcomes from its run log) or any
    module-level task with the same signature for every parameter set × scene × seed on any
    concurrent.futures.Executor (default: a local process pool, 'forkserver' or 'spawn' context
    since a GL context does not survive fork; dask.distributed's ``Client.get_executor()`` works
    unchanged), with a tqdm progress bar and an on-disk cache (one JSON file per task, named by
    the hash of its inputs) so that an interrupted sweep resumes where it stopped. The result is
    a pandas DataFrame, one row per task, in task order whatever the executor.
"""

from __future__ import annotations

from .carving import (  # noqa: F401  (_object_centre, _far_plane: paper.py, test_paper.py)
    CarvedScene,
    CarvingSetup,
    _far_plane,
    _object_centre,
    carve_once,
    make_evaluation_function,
    make_planner,
)
from .gain_study import calibrate_lambda_n, entropy_task, map_entropy  # issue 16
from .landscapes import (  # noqa: F401  (_pose_at: used by humanoid_nbv.paper)
    Fig3Study,
    _pose_at,
    compute_landscape,
    fig3_landscapes,
    fig3_study,
)
from .planner_comparison import compare_planners
from .sweeps import (
    OPTION_SECTIONS,
    OUTCOME_COLUMNS,
    QUICK_RUN_OPTIONS,
    QUICK_RUN_PARAMETERS,
    build_identity,
    default_executor,
    outcomes_of_log,
    parameter_grid,
    run_task,
    sweep,
    task_config,
    task_key,
)

__all__ = [
    "CarvedScene",
    "CarvingSetup",
    "OPTION_SECTIONS",
    "OUTCOME_COLUMNS",
    "QUICK_RUN_OPTIONS",
    "QUICK_RUN_PARAMETERS",
    "calibrate_lambda_n",
    "carve_once",
    "compare_planners",
    "compute_landscape",
    "default_executor",
    "entropy_task",
    "Fig3Study",
    "fig3_landscapes",
    "fig3_study",
    "make_evaluation_function",
    "make_planner",
    "map_entropy",
    "outcomes_of_log",
    "parameter_grid",
    "run_task",
    "sweep",
    "task_config",
    "task_key",
    "build_identity",
]
