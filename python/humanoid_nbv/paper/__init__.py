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
sculpture at 0.1 / 0.2 m, coverage against stereo range) are in :mod:`.full_size` and part of
the full run (``full_size`` of :func:`reproduce`).
"""

from .experiments import (
    FULL,
    QUICK,
    Figures,
    ReproduceConfig,
    cached,
    criterion_study,
    delta_sweep,
    draw_figures,
    fig2_pair,
    restart_study,
)
from .full_size import FULL_SIZE, QUICK_FULL_SIZE, FullSizeConfig, full_size_study
from .reproduce import reproduce

__all__ = [
    "FULL",
    "FULL_SIZE",
    "FullSizeConfig",
    "QUICK_FULL_SIZE",
    "QUICK",
    "Figures",
    "ReproduceConfig",
    "cached",
    "criterion_study",
    "delta_sweep",
    "draw_figures",
    "fig2_pair",
    "full_size_study",
    "reproduce",
    "restart_study",
]
