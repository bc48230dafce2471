"""The modeling loop (paper §III-B): the public namespace of the modeling stage.

The C++ :class:`ModelingSession` does the work (sense → carve → landmarks → NBV → posture);
the Python side is split by job and re-exported here:

- :mod:`humanoid_nbv.config`: RunConfig, parameter files, presets, building the session;
- :mod:`humanoid_nbv.records`: the run log's records ↔ JSON, the summary table;
- :mod:`humanoid_nbv.runner`: :func:`run_modeling` (run log, grids, checkpoints, pictures,
  resume) and the observable-surface cache.
"""

from __future__ import annotations

from ._core.modeling import *  # noqa: F403
from ._core.modeling import (  # noqa: F401
    ModelingEvent,
    ModelingOptions,
    ModelingSession,
    PostureAttempt,
    SessionState,
    StageTimes,
    ViewRecord,
    view_seed,
)
from .config import (  # noqa: F401
    RunConfig,
    build_session,
    config_from_parameters,
    load_parameter_file,
    load_preset,
    make_camera,
    make_robot,
    make_scene,
    merge_parameters,
    preset_names,
)
from .grid import ObservableOptions, compute_observable_surface  # noqa: F401  (ground truth)
from .records import (  # noqa: F401
    OBSERVABLE_DEFINITION,
    SCHEMA,
    SCHEMA_VERSION,
    attempt_dict,
    landmark_dict,
    pose_dict,
    pose_from_dict,
    state_dict,
    state_from_dict,
    strip_timings,
    summary_table,
    timing_dict,
    view_dict,
)
from .runner import RunResult, observable_mask, run_modeling  # noqa: F401
